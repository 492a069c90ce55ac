//! Light-time delay of a piecewise-linear signal.
//!
//! Co-simulation inputs are held constant over each communication step, or, when the master
//! passes their derivatives, follow a straight line over it; either way the transmitter's
//! pointing is piecewise linear in time (with zero slopes under a zero-order hold). Keeping its
//! breakpoints and slopes makes the delayed value exact for any sequence of step sizes and for
//! delays shorter or longer than a step. The signal begins with its first record: nothing was
//! sent before it.

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// A two-axis value (a pointing direction) and its rate of change.
pub type Sample = ([f64; 2], [f64; 2]);

/// A two-axis signal delayed by a fixed time, kept as its breakpoints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DelayLine {
    delay: f64,
    /// (t_i, u_i, du_i): u(t) = u_i + du_i (t - t_i) from t_i until the next breakpoint; times
    /// strictly increase.
    history: VecDeque<(f64, [f64; 2], [f64; 2])>,
    /// Time of the first record.
    begins: Option<f64>,
}

impl DelayLine {
    /// An empty line delaying by `delay` [s].
    pub fn new(delay: f64) -> Self {
        DelayLine { delay, history: VecDeque::new(), begins: None }
    }

    /// The delay [s].
    pub fn delay(&self) -> f64 {
        self.delay
    }

    /// Records that the signal is `value` at `time` and changes at `rate` from then on,
    /// forgetting what no later query can reach.
    pub fn record(&mut self, time: f64, value: [f64; 2], rate: [f64; 2]) {
        self.begins.get_or_insert(time);
        while self.history.back().is_some_and(|&(t, _, _)| t >= time) {
            self.history.pop_back();
        }
        // A held signal that did not change needs no new breakpoint.
        let unchanged = self.history.back().is_some_and(|&(_, u, du)| u == value && du == rate && rate == [0.0; 2]);
        if !unchanged {
            self.history.push_back((time, value, rate));
        }
        let horizon = time - self.delay;
        while self.history.len() >= 2 && self.history[1].0 <= horizon {
            self.history.pop_front();
        }
    }

    /// The value and rate at `now - delay`, where `current` holds at `now`; `None` while that
    /// time lies before the signal began.
    pub fn delayed(&self, now: f64, current: Sample) -> Option<Sample> {
        let s = now - self.delay;
        if s >= now {
            return Some(current);
        }
        if self.begins.is_none_or(|b| s < b) {
            return None;
        }
        let i = self.history.partition_point(|&(t, _, _)| t <= s);
        let (t, u, du) = self.history[i.saturating_sub(1)];
        Some(([u[0] + du[0] * (s - t), u[1] + du[1] * (s - t)], du))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steps a signal that switches from 0 to 1 at `t_switch` with the given step sizes and
    /// returns the first communication point at which the delayed value is 1.
    fn arrival(delay: f64, t_switch: f64, steps: impl Iterator<Item = f64>) -> f64 {
        let mut line = DelayLine::new(delay);
        let mut t = 0.0;
        for h in steps {
            let u = [if t >= t_switch { 1.0 } else { 0.0 }, 0.0];
            line.record(t, u, [0.0; 2]);
            t += h;
            let next_u = [if t >= t_switch { 1.0 } else { 0.0 }, 0.0];
            if line.delayed(t, (next_u, [0.0; 2])).map(|d| d.0) == Some([1.0, 0.0]) {
                return t;
            }
        }
        f64::NAN
    }

    #[test]
    fn step_arrives_after_the_delay_for_any_step_sequence() {
        let uniform = arrival(16.68, 2.0, std::iter::repeat(0.5));
        assert!((uniform - 19.0).abs() < 1e-9, "{uniform}");
        let variable = arrival(16.68, 2.0, [0.3, 1.7, 0.05, 2.0].into_iter().cycle());
        assert!((18.68..18.68 + 2.0).contains(&variable), "{variable}");
        let coarse = arrival(0.7, 2.0, std::iter::repeat(2.0));
        assert!((coarse - 4.0).abs() < 1e-12, "{coarse}");
    }

    #[test]
    fn history_stays_bounded() {
        let mut line = DelayLine::new(1.0);
        for k in 0..10_000 {
            line.record(k as f64 * 0.1, [k as f64, 0.0], [0.0; 2]);
        }
        assert!(line.history.len() <= 12, "{}", line.history.len());
        assert_eq!(line.delayed(1000.0, ([0.0; 2], [0.0; 2])), Some(([9990.0, 0.0], [0.0; 2])));
    }

    #[test]
    fn nothing_arrives_from_before_the_signal_began() {
        let mut line = DelayLine::new(5.0);
        let now = ([9.0, 9.0], [0.0; 2]);
        assert_eq!(line.delayed(0.0, now), None);
        line.record(0.0, [1.0, 2.0], [0.0; 2]);
        assert_eq!(line.delayed(4.9, now), None);
        assert_eq!(line.delayed(5.0, now), Some(([1.0, 2.0], [0.0; 2])));
        assert_eq!(DelayLine::new(0.0).delayed(3.0, ([7.0, 0.0], [1.0, 0.0])), Some(([7.0, 0.0], [1.0, 0.0])));
    }

    #[test]
    fn a_signal_with_its_rates_is_delayed_exactly_at_any_step() {
        // u(t) = sin t sampled with its derivative at the communication points: the delayed
        // value is the straight line through the last breakpoint before now - delay.
        for h in [0.01, 0.05, 0.3] {
            let mut line = DelayLine::new(2.345);
            let (mut t, mut recorded) = (0.0, vec![]);
            while t < 10.0 {
                line.record(t, [t.sin(), 0.0], [t.cos(), 0.0]);
                recorded.push(t);
                t += h;
            }
            let s = t - 2.345;
            let (u, du) = line.delayed(t, ([0.0; 2], [0.0; 2])).unwrap();
            let t_i = recorded.into_iter().rfind(|&r| r <= s).unwrap();
            assert!((u[0] - (t_i.sin() + t_i.cos() * (s - t_i))).abs() < 1e-9 * h, "{h}");
            assert!((u[0] - s.sin()).abs() < h * h, "{h}: second order in the step");
            assert_eq!(du[0], t_i.cos());
        }
    }
}
