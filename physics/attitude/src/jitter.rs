//! Inertial attitude jitter of the platform: two independent axes, each the closed loop of a
//! double-integrator plant, the controller K(s) and a star tracker (paper section "Spacecraft
//! control", Fig. 2).
//!
//! Per axis, with theta the attitude, omega its rate and x_c the controller state:
//!
//!   theta' = omega,   omega' = u + a,   x_c' = A_c x_c + B_c e,   u = C_c x_c + D_c e,
//!
//! where u = K(s) e is the commanded angular acceleration (torque / J), a the disturbance
//! acceleration (thruster torque noise and external torques, divided by J), and
//! e = -(theta(t_k) + n_k) the star-tracker error, sampled at `str_rate` and held.
//!
//! Both inputs are piecewise constant on an internal grid of step dt = 1/`internal_rate`
//! (an integer divisor of the star-tracker period), so the zero-order-hold discretisation
//! x_{n+1} = Phi x_n + Gamma [e_n, a_n] (matrix exponential) is exact. The controller's poles
//! near 27 rad/s are resolved at any rate; only the noise bandwidth depends on dt.
//!
//! The grid is fixed in time, so any sequence of communication steps, shorter or longer than dt,
//! gives the same trajectory at common time points: between grid points the state is propagated
//! exactly from the last one (to the nearest nanosecond).

use crate::controller::Controller;
use nalgebra::{SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

type State = SVector<f64, 5>;
type Transition = SMatrix<f64, 5, 5>;
type InputMatrix = SMatrix<f64, 5, 2>;
type Augmented = SMatrix<f64, 7, 7>;

/// Propagation between grid points, in whole nanoseconds: exp(M 2^j ns) for every bit j of a
/// grid interval. Any time into the interval is a product of at most 24 of them (10 ms grid) on
/// one vector, four times cheaper than a matrix exponential per output (`lisa-acq bench`).
/// Rounding the time to 1 ns moves the attitude by its rate times 0.5 ns, some 1e-16 rad.
#[derive(Debug, Clone)]
struct Between {
    powers: Vec<Augmented>,
}

impl Between {
    fn new(dynamics: &AxisDynamics, dt: f64) -> Between {
        // Enough bits for a whole interval: a time rounded up to the next grid point included.
        let bits = u64::BITS - ((dt * 1e9).ceil() as u64).leading_zeros();
        Between { powers: (0..bits as i32).map(|j| dynamics.augmented_exp(2f64.powi(j) * 1e-9)).collect() }
    }

    fn propagate(&self, x: &State, u: &SVector<f64, 2>, nanoseconds: u64) -> State {
        let mut z = SVector::<f64, 7>::zeros();
        z.fixed_rows_mut::<5>(0).copy_from(x);
        z.fixed_rows_mut::<2>(5).copy_from(u);
        for (j, e) in self.powers.iter().enumerate() {
            if nanoseconds >> j & 1 == 1 {
                z = e * z;
            }
        }
        z.fixed_rows::<5>(0).into_owned()
    }
}

/// Everything that defines a jitter realisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JitterConfig {
    /// The attitude controller K(s) [1/s^2 per rad of error].
    pub controller: Controller,
    /// Star-tracker noise per axis, 1 sigma [rad].
    pub str_noise: f64,
    /// Star-tracker sample rate [Hz].
    pub str_rate: f64,
    /// Thruster torque noise, one-sided amplitude spectral density [N m/sqrt(Hz)].
    pub torque_noise_asd: f64,
    /// Moment of inertia J about each axis [kg m^2].
    pub inertia: f64,
    /// Rate of the internal grid [Hz]; an integer multiple of `str_rate`.
    pub internal_rate: f64,
    /// Time the loop runs before the start time, so that the jitter is stationary from the first
    /// output on [s].
    pub settle_time: f64,
    /// Seed of the star-tracker and torque noise streams.
    pub seed: u64,
}

impl JitterConfig {
    /// Refuses values outside their physical ranges, naming the first one.
    pub fn check(&self) -> Result<(), String> {
        for (name, x, positive) in [
            ("str_noise", self.str_noise, false),
            ("str_rate", self.str_rate, true),
            ("torque_noise_asd", self.torque_noise_asd, false),
            ("inertia", self.inertia, true),
            ("internal_rate", self.internal_rate, true),
            ("settle_time", self.settle_time, false),
        ] {
            let ok = x.is_finite() && if positive { x > 0.0 } else { x >= 0.0 };
            if !ok {
                let what = if positive { "positive" } else { "non-negative" };
                return Err(format!("{name} must be {what} and finite, got {x}"));
            }
        }
        self.substeps().map(drop)
    }

    /// Internal steps per star-tracker sample.
    pub fn substeps(&self) -> Result<u64, String> {
        let ratio = self.internal_rate / self.str_rate;
        let n = ratio.round();
        if n < 1.0 || (ratio - n).abs() > 1e-9 * ratio {
            return Err(format!(
                "internal_rate {} Hz must be an integer multiple of str_rate {} Hz",
                self.internal_rate, self.str_rate
            ));
        }
        Ok(n as u64)
    }
}

/// Continuous closed-loop matrices of one axis: state [theta, omega, x_c], inputs [e, a].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AxisDynamics {
    a: Transition,
    b: InputMatrix,
}

impl AxisDynamics {
    /// The loop of the double-integrator plant closed by `k`.
    pub fn new(k: &Controller) -> Result<AxisDynamics, String> {
        let ss = k.state_space()?;
        let mut a = Transition::zeros();
        a[(0, 1)] = 1.0;
        for j in 0..3 {
            a[(1, 2 + j)] = ss.c[j];
            for i in 0..3 {
                a[(2 + i, 2 + j)] = ss.a[(i, j)];
            }
        }
        let mut b = InputMatrix::zeros();
        b[(1, 0)] = ss.d;
        b[(1, 1)] = 1.0;
        for i in 0..3 {
            b[(2 + i, 0)] = ss.b[i];
        }
        Ok(AxisDynamics { a, b })
    }

    /// exp([[A, B], [0, 0]] dt): propagates [x; u] over dt with the inputs u held.
    fn augmented_exp(&self, dt: f64) -> Augmented {
        let mut m = Augmented::zeros();
        m.fixed_view_mut::<5, 5>(0, 0).copy_from(&(self.a * dt));
        m.fixed_view_mut::<5, 2>(0, 5).copy_from(&(self.b * dt));
        m.exp()
    }

    /// Zero-order-hold discretisation over `dt`: the top blocks of exp([[A, B], [0, 0]] dt).
    pub fn discretize(&self, dt: f64) -> (Transition, InputMatrix) {
        let e = self.augmented_exp(dt);
        (e.fixed_view::<5, 5>(0, 0).into_owned(), e.fixed_view::<5, 2>(0, 5).into_owned())
    }

    /// Largest modulus of the eigenvalues of the loop closed at the star-tracker samples; below 1
    /// for a stable sampled-data loop.
    pub fn sampled_spectral_radius(&self, sample_period: f64) -> f64 {
        let (phi, gamma) = self.discretize(sample_period);
        let mut m = phi;
        for i in 0..5 {
            m[(i, 0)] -= gamma[(i, 0)];
        }
        m.complex_eigenvalues().iter().map(|z| z.norm()).fold(0.0, f64::max)
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Axis {
    x: State,
    /// Star-tracker error held over the current sample period.
    measured_error: f64,
    /// Thruster noise acceleration over the current internal interval.
    noise_acceleration: f64,
    str_rng: ChaCha8Rng,
    torque_rng: ChaCha8Rng,
}

/// The two-axis jitter generator; state on the internal grid, outputs at any time.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Jitter {
    dynamics: AxisDynamics,
    phi: Transition,
    gamma: InputMatrix,
    dt: f64,
    substeps: u64,
    str_noise: f64,
    /// Standard deviation of the thruster noise acceleration held over one interval.
    noise_acceleration_sigma: f64,
    start: f64,
    /// Grid index of the state: it is at time start + n dt.
    n: u64,
    axes: [Axis; 2],
    /// External acceleration (torque / J) for intervals from `external_from` on; earlier ones
    /// use `previous_external`.
    external: [f64; 2],
    previous_external: [f64; 2],
    external_from: u64,
    /// Built on first use (and again after deserialisation): it follows from `dynamics` and `dt`.
    #[serde(skip)]
    between: std::sync::OnceLock<Between>,
}

impl Jitter {
    /// Checks the configuration, closes the loop and lets it settle for `settle_time` before
    /// `start`.
    pub fn new(config: &JitterConfig, start: f64) -> Result<Jitter, String> {
        config.check()?;
        let substeps = config.substeps()?;
        let dynamics = AxisDynamics::new(&config.controller)?;
        let radius = dynamics.sampled_spectral_radius(1.0 / config.str_rate);
        if radius.is_nan() || radius >= 1.0 {
            return Err(format!(
                "the controller does not stabilise the loop sampled at {} Hz (spectral radius {radius:.4})",
                config.str_rate
            ));
        }
        let dt = 1.0 / config.internal_rate;
        let (phi, gamma) = dynamics.discretize(dt);
        // One-sided ASD A of white torque noise, held over dt: variance A^2 / (2 dt).
        let noise_acceleration_sigma = config.torque_noise_asd / config.inertia / (2.0 * dt).sqrt();
        let axis = |k: u64| {
            let mut str_rng = ChaCha8Rng::seed_from_u64(config.seed);
            str_rng.set_stream(2 * k);
            let mut torque_rng = ChaCha8Rng::seed_from_u64(config.seed);
            torque_rng.set_stream(2 * k + 1);
            Axis { x: State::zeros(), measured_error: 0.0, noise_acceleration: 0.0, str_rng, torque_rng }
        };
        let mut j = Jitter {
            dynamics,
            phi,
            gamma,
            dt,
            substeps,
            str_noise: config.str_noise,
            noise_acceleration_sigma,
            start,
            n: 0,
            axes: [axis(0), axis(1)],
            external: [0.0; 2],
            previous_external: [0.0; 2],
            external_from: 0,
            between: std::sync::OnceLock::new(),
        };
        j.arrive();
        let settle = (config.settle_time / dt / substeps as f64).ceil() as u64 * substeps;
        for _ in 0..settle {
            j.advance();
        }
        j.n = 0;
        Ok(j)
    }

    /// The internal grid's step [s].
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    fn grid_time(&self, n: u64) -> f64 {
        self.start + n as f64 * self.dt
    }

    /// Draws the inputs of the interval that starts at the current grid point.
    fn arrive(&mut self) {
        let sample = self.n.is_multiple_of(self.substeps);
        for axis in &mut self.axes {
            if sample {
                let noise: f64 = axis.str_rng.sample(StandardNormal);
                axis.measured_error = -(axis.x[0] + self.str_noise * noise);
            }
            let noise: f64 = axis.torque_rng.sample(StandardNormal);
            axis.noise_acceleration = self.noise_acceleration_sigma * noise;
        }
    }

    fn external_for(&self, n: u64) -> [f64; 2] {
        if n >= self.external_from {
            self.external
        } else {
            self.previous_external
        }
    }

    fn inputs(&self, k: usize) -> SVector<f64, 2> {
        let axis = &self.axes[k];
        SVector::<f64, 2>::new(axis.measured_error, axis.noise_acceleration + self.external_for(self.n)[k])
    }

    fn advance(&mut self) {
        for k in 0..2 {
            let u = self.inputs(k);
            let axis = &mut self.axes[k];
            axis.x = self.phi * axis.x + self.gamma * u;
        }
        self.n += 1;
        self.arrive();
    }

    /// The first grid index at or after time t.
    fn grid_index_at_or_after(&self, t: f64) -> u64 {
        ((t - self.start) / self.dt - 1e-9).ceil().max(0.0) as u64
    }

    /// External angular acceleration (torque / J) per axis [rad/s^2], acting from the first
    /// grid point at or after `time`: external torques are sampled at the internal rate.
    pub fn set_external_acceleration(&mut self, time: f64, a: [f64; 2]) {
        if a == self.external {
            return;
        }
        self.previous_external = self.external_for(self.n);
        self.external = a;
        self.external_from = self.grid_index_at_or_after(time).max(self.n);
    }

    /// Advances the grid to the last grid point not after `time`.
    pub fn advance_to(&mut self, time: f64) {
        while self.grid_time(self.n + 1) <= time + 1e-9 * self.dt {
            self.advance();
        }
    }

    /// Attitude [rad] and rate [rad/s] of both axes at `time`, at or after the current grid point
    /// and before the next.
    pub fn at(&self, time: f64) -> [(f64, f64); 2] {
        let nanoseconds = ((time - self.grid_time(self.n)) * 1e9).round().max(0.0) as u64;
        let between = (nanoseconds > 0).then(|| self.between.get_or_init(|| Between::new(&self.dynamics, self.dt)));
        std::array::from_fn(|k| {
            let x = match between {
                Some(b) => b.propagate(&self.axes[k].x, &self.inputs(k), nanoseconds),
                None => self.axes[k].x,
            };
            (x[0], x[1])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn config(controller: Controller) -> JitterConfig {
        JitterConfig {
            controller,
            str_noise: 4.848_136_811e-6,
            str_rate: 10.0,
            torque_noise_asd: 1e-6,
            inertia: 1000.0,
            internal_rate: 100.0,
            settle_time: 300.0,
            seed: 7,
        }
    }

    fn series(j: &mut Jitter, times: impl Iterator<Item = f64>) -> Vec<[(f64, f64); 2]> {
        times
            .map(|t| {
                j.advance_to(t);
                j.at(t)
            })
            .collect()
    }

    #[test]
    fn propagation_between_grid_points_is_the_matrix_exponential() {
        let dynamics = AxisDynamics::new(&Controller::MID).unwrap();
        let between = Between::new(&dynamics, 0.01);
        let x = State::from([1e-6, -2e-7, 3e-4, -1e-3, 5e-2]);
        let u = SVector::<f64, 2>::new(4e-7, 1e-9);
        // A grid of 2^23 ns as well, where a time rounded up to the next grid point needs a bit
        // of its own.
        let binary = Between::new(&dynamics, 8_388_608e-9);
        for (b, ns) in [1, 999, 3_333_333, 6_666_667, 9_999_999, 10_000_000]
            .map(|ns| (&between, ns))
            .into_iter()
            .chain([(&binary, 8_388_607), (&binary, 8_388_608)])
        {
            let (phi, gamma) = dynamics.discretize(ns as f64 * 1e-9);
            let expected = phi * x + gamma * u;
            let got = b.propagate(&x, &u, ns);
            assert!((got - expected).norm() <= 1e-12 * expected.norm(), "{ns} ns: {got} vs {expected}");
        }
    }

    #[test]
    fn printed_controllers_close_stable_sampled_loops() {
        for k in [Controller::LOW, Controller::MID] {
            let r = AxisDynamics::new(&k).unwrap().sampled_spectral_radius(0.1);
            assert!(r < 0.999, "{r}");
        }
    }

    #[test]
    fn an_unstable_controller_is_refused() {
        let mut c = config(Controller::LOW);
        c.controller.num = [0.0, -309.0, -508.4, -87.1];
        assert!(Jitter::new(&c, 0.0).unwrap_err().contains("does not stabilise"));
    }

    #[test]
    fn same_seed_same_bits_and_reset_replays() {
        let c = config(Controller::MID);
        let grid = |n| (1..n).map(|i| i as f64 * 0.1);
        let a = series(&mut Jitter::new(&c, 0.0).unwrap(), grid(500));
        let b = series(&mut Jitter::new(&c, 0.0).unwrap(), grid(500));
        assert_eq!(a, b);
        let mut other = c;
        other.seed = 8;
        assert_ne!(series(&mut Jitter::new(&other, 0.0).unwrap(), grid(500)), a);
    }

    #[test]
    fn step_sequence_does_not_change_the_trajectory() {
        let c = config(Controller::LOW);
        let fine: Vec<f64> = (1..=400).map(|i| i as f64 * 0.05).collect();
        let a = series(&mut Jitter::new(&c, 0.0).unwrap(), fine.iter().copied());
        // Irregular steps, shorter and longer than the internal step, hitting the same points.
        let mut b_jitter = Jitter::new(&c, 0.0).unwrap();
        let mut t = 0.0;
        let mut k = 0;
        let pattern = [0.003, 0.047, 0.25, 0.0075, 0.0425, 0.15];
        while t < 20.0 - 1e-9 {
            t += pattern[k % pattern.len()];
            k += 1;
            b_jitter.advance_to(t);
            let here = b_jitter.at(t);
            let i = (t / 0.05).round() as usize;
            if (t - i as f64 * 0.05).abs() < 1e-9 && i >= 1 {
                for axis in 0..2 {
                    let (x, y) = (here[axis].0, a[i - 1][axis].0);
                    assert!((x - y).abs() <= 1e-12 * y.abs().max(1e-9), "t={t}: {x} vs {y}");
                }
            }
        }
    }

    #[test]
    fn torque_acts_through_the_inertia() {
        let mut c = config(Controller::LOW);
        c.str_noise = 0.0;
        c.torque_noise_asd = 0.0;
        let mut j = Jitter::new(&c, 0.0).unwrap();
        j.set_external_acceleration(0.0, [1e-6, 0.0]);
        j.advance_to(1.0);
        let [(x, _), (y, _)] = j.at(1.0);
        // Over one second the loop barely reacts: theta ~ a t^2 / 2.
        assert!((x - 0.5e-6).abs() < 0.05e-6, "{x}");
        assert_eq!(y, 0.0);
    }
}
