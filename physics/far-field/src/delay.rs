//! Light-time delay of a piecewise-constant signal.
//!
//! Co-simulation inputs are held constant over each communication step, so the transmitter's
//! pointing is a step function of time. Keeping its breakpoints makes the delayed value exact for
//! any sequence of step sizes and for delays shorter or longer than a step. The signal begins
//! with its first record: nothing was sent before it.

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DelayLine<T> {
    delay: f64,
    /// (t_i, u_i): u_i holds from t_i until the next breakpoint; times strictly increase.
    history: VecDeque<(f64, T)>,
    /// Time of the first record.
    begins: Option<f64>,
}

impl<T: Copy + PartialEq> DelayLine<T> {
    pub fn new(delay: f64) -> Self {
        DelayLine { delay, history: VecDeque::new(), begins: None }
    }

    pub fn delay(&self) -> f64 {
        self.delay
    }

    /// Records that `value` holds from `time` on, forgetting what no later query can reach.
    pub fn record(&mut self, time: f64, value: T) {
        self.begins.get_or_insert(time);
        while self.history.back().is_some_and(|&(t, _)| t >= time) {
            self.history.pop_back();
        }
        if self.history.back().map(|&(_, u)| u) != Some(value) {
            self.history.push_back((time, value));
        }
        let horizon = time - self.delay;
        while self.history.len() >= 2 && self.history[1].0 <= horizon {
            self.history.pop_front();
        }
    }

    /// The value at `now - delay`, where `current` holds from `now` on; `None` while that time
    /// lies before the signal began.
    pub fn delayed(&self, now: f64, current: T) -> Option<T> {
        let s = now - self.delay;
        if s >= now {
            return Some(current);
        }
        if self.begins.is_none_or(|b| s < b) {
            return None;
        }
        let i = self.history.partition_point(|&(t, _)| t <= s);
        Some(self.history[i.saturating_sub(1)].1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steps a signal that switches from 0 to 1 at `t_switch` with the given step sizes and
    /// returns the first communication point at which the delayed value is 1.
    fn arrival(delay: f64, t_switch: f64, steps: impl Iterator<Item = f64>) -> f64 {
        let mut line = DelayLine::<[f64; 1]>::new(delay);
        let mut t = 0.0;
        for h in steps {
            let u = [if t >= t_switch { 1.0 } else { 0.0 }];
            line.record(t, u);
            t += h;
            let next_u = [if t >= t_switch { 1.0 } else { 0.0 }];
            if line.delayed(t, next_u) == Some([1.0]) {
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
        let mut line = DelayLine::<[f64; 1]>::new(1.0);
        for k in 0..10_000 {
            line.record(k as f64 * 0.1, [k as f64]);
        }
        assert!(line.history.len() <= 12, "{}", line.history.len());
        assert_eq!(line.delayed(1000.0, [0.0]), Some([9990.0]));
    }

    #[test]
    fn nothing_arrives_from_before_the_signal_began() {
        let mut line = DelayLine::<[f64; 2]>::new(5.0);
        assert_eq!(line.delayed(0.0, [9.0, 9.0]), None);
        line.record(0.0, [1.0, 2.0]);
        assert_eq!(line.delayed(4.9, [9.0, 9.0]), None);
        assert_eq!(line.delayed(5.0, [9.0, 9.0]), Some([1.0, 2.0]));
        assert_eq!(DelayLine::<[f64; 1]>::new(0.0).delayed(3.0, [7.0]), Some([7.0]));
    }
}
