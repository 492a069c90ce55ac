//! What a campaign estimates: a proportion of its runs, with an exact confidence interval.

use serde::Serialize;
use statrs::distribution::{Beta, ContinuousCDF};

/// A proportion with its 95 % Clopper-Pearson interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Proportion {
    /// The runs that counted.
    pub successes: u64,
    /// The runs.
    pub trials: u64,
    /// successes / trials (0 without trials).
    pub value: f64,
    /// The interval's lower bound.
    pub low: f64,
    /// The interval's upper bound.
    pub high: f64,
}

/// k of n with the exact (Clopper-Pearson) two-sided 95 % interval.
pub fn clopper_pearson(k: u64, n: u64) -> Proportion {
    clopper_pearson_at(k, n, 0.95)
}

/// k of n with the exact (Clopper-Pearson) two-sided interval of confidence `level` (0.95: each
/// bound is exceeded with probability 2.5 %).
pub fn clopper_pearson_at(k: u64, n: u64, level: f64) -> Proportion {
    let alpha = 1.0 - level;
    let (kf, nf) = (k as f64, n as f64);
    let low = if k == 0 { 0.0 } else { Beta::new(kf, nf - kf + 1.0).expect("valid").inverse_cdf(alpha / 2.0) };
    let high = if k == n { 1.0 } else { Beta::new(kf + 1.0, nf - kf).expect("valid").inverse_cdf(1.0 - alpha / 2.0) };
    Proportion { successes: k, trials: n, value: if n == 0 { f64::NAN } else { kf / nf }, low, high }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clopper_pearson_matches_known_values() {
        // 5 of 100: the exact interval is [1.64 %, 11.28 %].
        let p = clopper_pearson(5, 100);
        assert!((p.low - 0.01643).abs() < 2e-5 && (p.high - 0.11284).abs() < 2e-5, "{p:?}");
        let z = clopper_pearson(0, 60_000);
        assert_eq!(z.low, 0.0);
        assert!((z.high - 6.148e-5).abs() < 1e-7, "{z:?}");
    }
}
