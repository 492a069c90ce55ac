//! Light-time delay of a piecewise-constant signal.
//!
//! Co-simulation inputs are held constant over each communication step, so the transmitter's
//! pointing is a step function of time. Keeping its breakpoints makes the delayed value exact for
//! any sequence of step sizes and for delays shorter or longer than a step.

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DelayLine<T> {
    delay: f64,
    /// (t_i, u_i): u_i holds from t_i until the next breakpoint; times strictly increase.
    history: VecDeque<(f64, T)>,
}

impl<T: Copy + PartialEq> DelayLine<T> {
    pub fn new(delay: f64) -> Self {
        DelayLine {
            delay,
            history: VecDeque::new(),
        }
    }

    pub fn delay(&self) -> f64 {
        self.delay
    }

    /// Records that `value` holds from `time` on, forgetting what no later query can reach.
    pub fn record(&mut self, time: f64, value: T) {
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

    /// The value at `now - delay`, where `current` holds from `now` on. Before the first record
    /// the signal is taken to have had its first value for ever.
    pub fn delayed(&self, now: f64, current: T) -> T {
        let s = now - self.delay;
        if s >= now || self.history.is_empty() {
            return current;
        }
        let i = self.history.partition_point(|&(t, _)| t <= s);
        self.history[i.saturating_sub(1)].1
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
            if line.delayed(t, next_u)[0] == 1.0 {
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
        assert_eq!(line.delayed(1000.0, [0.0]), [9990.0]);
    }

    #[test]
    fn before_the_first_record_the_first_value_holds() {
        let mut line = DelayLine::<[f64; 2]>::new(5.0);
        line.record(0.0, [1.0, 2.0]);
        assert_eq!(line.delayed(1.0, [9.0, 9.0]), [1.0, 2.0]);
    }
}
