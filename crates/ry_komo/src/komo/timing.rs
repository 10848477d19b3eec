//! Times to steps: RAI's indexing of phase times onto slices.

use super::{Komo, Result};
use crate::KomoError;

/// Checks the `times` argument of an objective or switch: finite numbers (a NaN time
/// would silently become step 0, an infinite one a wrapped step), at most two of them.
pub(crate) fn check_times(times: &[f64], what: &str) -> Result<()> {
    if times.len() > 2 {
        return Err(KomoError::Shape {
            what: format!("{what}: times"),
            expected: "[], [time] or [start, end]".to_owned(),
            given: format!("{} values {times:?}", times.len()),
        });
    }
    if times.iter().any(|t| !t.is_finite()) {
        return Err(KomoError::NotFinite {
            what: format!("{what}: times (a negative time means the end)"),
            given: format!("{times:?}"),
        });
    }
    Ok(())
}

impl Komo {
    /// RAI's map from a phase time to a step: `floor(t·S + 0.500001) − 1`.
    #[must_use]
    pub fn step_of(&self, time: f64) -> i64 {
        (time * self.slices_per_phase as f64 + 0.500_001).floor() as i64 - 1
    }

    /// The active steps of a `times` list (RAI's conventions; see behaviour.md §O1.1).
    pub fn steps_of(&mut self, times: &[f64]) -> Vec<usize> {
        self.steps_shifted(times, 0, 0)
    }

    /// The active steps of `times` with the first and last step shifted before clipping
    /// (RAI's `deltaFromStep`, `deltaToStep` of `addObjective`).
    pub(crate) fn steps_shifted(&mut self, times: &[f64], delta_from: i64, delta_to: i64) -> Vec<usize> {
        let last = self.steps as i64 - 1;
        let (from, to) = self.raw_steps(times);
        if from > last {
            self.warnings.push(format!(
                "objective times {times:?} are beyond the time horizon ({} phases)",
                self.phases
            ));
        }
        let (from, to) = ((from + delta_from).max(0), (to + delta_to).min(last));
        if from > to {
            return Vec::new();
        }
        (from as usize..=to as usize).collect()
    }

    /// First and last step of `times` before clipping.
    pub(super) fn raw_steps(&self, times: &[f64]) -> (i64, i64) {
        let last = self.steps as i64 - 1;
        match times {
            [] => (0, last),
            [t0] => {
                let s = if *t0 < 0.0 { last } else { self.step_of(*t0) };
                (s, s)
            }
            [t0, t1, ..] => (
                if *t0 < 0.0 { last } else { self.step_of(*t0) },
                if *t1 < 0.0 { last } else { self.step_of(*t1) },
            ),
        }
    }
}
