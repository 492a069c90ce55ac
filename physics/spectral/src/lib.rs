//! Statistics of a sampled signal: the one-sided power spectral density by Welch's method, its
//! cumulative integral, and the normalised auto-correlation with the two widths the paper uses
//! (peak-to-zero tau_0 and half-maximum tau_1/2, section "Spacecraft control").

#![forbid(unsafe_code)]
#![warn(missing_docs)]
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// A one-sided PSD: frequencies [Hz] and densities [unit^2/Hz].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Psd {
    /// Frequencies [Hz], from the first bin above zero.
    pub frequency: Vec<f64>,
    /// The one-sided density at each frequency [unit^2/Hz].
    pub density: Vec<f64>,
}

impl Psd {
    /// Running integral of the density from 0 to each frequency (trapezoidal) [unit^2]; its last
    /// value is the variance the spectrum holds.
    pub fn cumulative(&self) -> Vec<f64> {
        let mut acc = 0.0;
        let mut out = Vec::with_capacity(self.density.len());
        out.push(0.0);
        for i in 1..self.density.len() {
            acc += 0.5 * (self.density[i] + self.density[i - 1]) * (self.frequency[i] - self.frequency[i - 1]);
            out.push(acc);
        }
        out
    }
}

/// Welch's estimate with Hann-windowed segments of `segment` samples, half overlapping, mean
/// removed per segment, scaled so that the integral over frequency is the variance.
pub fn welch(x: &[f64], sample_rate: f64, segment: usize) -> Psd {
    assert!(segment >= 2 && x.len() >= segment, "need at least one segment of {segment} samples");
    let window: Vec<f64> =
        (0..segment).map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / segment as f64).cos()).collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPlanner::new().plan_fft_forward(segment);
    let bins = segment / 2 + 1;
    let mut density = vec![0.0; bins];
    let mut count = 0;
    let mut start = 0;
    let mut buf = vec![Complex::new(0.0, 0.0); segment];
    while start + segment <= x.len() {
        let s = &x[start..start + segment];
        let mean = s.iter().sum::<f64>() / segment as f64;
        for (b, (&v, &w)) in buf.iter_mut().zip(s.iter().zip(&window)) {
            *b = Complex::new((v - mean) * w, 0.0);
        }
        fft.process(&mut buf);
        for (k, d) in density.iter_mut().enumerate() {
            *d += buf[k].norm_sqr();
        }
        count += 1;
        start += segment / 2;
    }
    let scale = 1.0 / (sample_rate * power * count as f64);
    for (k, d) in density.iter_mut().enumerate() {
        let one_sided = if k == 0 || (segment.is_multiple_of(2) && k == bins - 1) { 1.0 } else { 2.0 };
        *d *= scale * one_sided;
    }
    let frequency = (0..bins).map(|k| k as f64 * sample_rate / segment as f64).collect();
    Psd { frequency, density }
}

/// Normalised auto-correlation r(k)/r(0) for lags 0..max_lag (biased estimator, mean removed),
/// computed by FFT.
pub fn autocorrelation(x: &[f64], max_lag: usize) -> Vec<f64> {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let size = (2 * n).next_power_of_two();
    let mut planner = FftPlanner::new();
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .map(|&v| Complex::new(v - mean, 0.0))
        .chain(std::iter::repeat(Complex::new(0.0, 0.0)))
        .take(size)
        .collect();
    planner.plan_fft_forward(size).process(&mut buf);
    for b in &mut buf {
        *b = Complex::new(b.norm_sqr(), 0.0);
    }
    planner.plan_fft_inverse(size).process(&mut buf);
    let r0 = buf[0].re;
    buf.iter().take(max_lag.min(n - 1) + 1).map(|c| c.re / r0).collect()
}

/// The first lag [s] at which the normalised auto-correlation falls to `level`, linearly
/// interpolated between samples; `None` if it never does.
pub fn first_fall_to(acf: &[f64], sample_rate: f64, level: f64) -> Option<f64> {
    let i = acf.windows(2).position(|w| w[0] > level && w[1] <= level)?;
    let frac = (acf[i] - level) / (acf[i] - acf[i + 1]);
    Some((i as f64 + frac) / sample_rate)
}

/// Root mean square about the mean.
pub fn rms(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// Correlation coefficient of two equally long series.
pub fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let cov: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    cov / (n * rms(x) * rms(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic AR(1) series x_k = rho x_{k-1} + w_k with a simple LCG for w.
    fn ar1(rho: f64, n: usize) -> Vec<f64> {
        let mut state: u64 = 12345;
        let mut uniform = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut x = 0.0;
        (0..n)
            .map(|_| {
                x = rho * x + uniform();
                x
            })
            .collect()
    }

    #[test]
    fn psd_integrates_to_the_variance() {
        let x = ar1(0.9, 1 << 16);
        let psd = welch(&x, 10.0, 1024);
        let total = *psd.cumulative().last().unwrap();
        let var = rms(&x).powi(2);
        assert!((total / var - 1.0).abs() < 0.03, "{total} vs {var}");
    }

    #[test]
    fn autocorrelation_of_ar1_is_geometric() {
        let rho: f64 = 0.9;
        let acf = autocorrelation(&ar1(rho, 1 << 17), 50);
        for k in [1usize, 5, 10] {
            assert!((acf[k] - rho.powi(k as i32)).abs() < 0.02, "lag {k}: {}", acf[k]);
        }
        let half = first_fall_to(&acf, 1.0, 0.5).unwrap();
        let expected = 0.5f64.ln() / rho.ln();
        assert!((half - expected).abs() < 0.3, "{half} vs {expected}");
    }

    #[test]
    fn independent_series_are_uncorrelated() {
        let x = ar1(0.5, 50_000);
        let y: Vec<f64> = ar1(0.5, 100_000).split_off(50_000);
        assert!(correlation(&x, &y).abs() < 0.03);
        assert!((correlation(&x, &x) - 1.0).abs() < 1e-12);
    }
}
