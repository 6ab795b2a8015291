//! Robot caregivers from an earlier run: what each of the robots of one of its worlds
//! learned, as the caregiver it makes (see [`crate::teacher`]).

use crate::teacher::Teacher;
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;

/// The robots of one world of an earlier run, as caregivers: caregiver i of repetition r is
/// robot i of the run's repetition r, or of repetition `rep` where that is set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Tutors {
    /// The checkpoint they were read from (in messages only: the teachers are what a run's
    /// scenario hash covers).
    #[serde(skip)]
    pub checkpoint: PathBuf,
    /// The run's sweep point.
    pub point: u32,
    /// The run's condition, by name.
    pub condition: String,
    /// The run's repetition that teaches every repetition; `None`: each its own.
    pub rep: Option<u32>,
    /// The run's repetitions (>= 1).
    pub reps: u32,
    /// The run's robots per repetition (>= 1).
    pub robots: u32,
    /// Every robot's teacher, repetition by repetition, `robots` each.
    teachers: Vec<Arc<Teacher>>,
}

impl Tutors {
    /// The tutors of `teachers`, the run's robots of sweep point `point` and condition
    /// `condition`, `robots` (>= 1) per repetition, repetition by repetition (their count a
    /// whole multiple of `robots`).
    pub fn new(
        checkpoint: PathBuf,
        point: u32,
        condition: String,
        rep: Option<u32>,
        robots: u32,
        teachers: Vec<Teacher>,
    ) -> Self {
        debug_assert!(robots >= 1 && teachers.len().is_multiple_of(robots as usize));
        Self {
            checkpoint,
            point,
            condition,
            rep,
            reps: (teachers.len() / robots as usize) as u32,
            robots,
            teachers: teachers.into_iter().map(Arc::new).collect(),
        }
    }

    /// The teacher of caregiver `index` of repetition `rep`; none where the run has no such
    /// robot (a scenario whose caregivers it cannot cover is refused when compiled).
    pub fn of(&self, rep: u32, index: u32) -> Option<&Arc<Teacher>> {
        let rep = self.rep.unwrap_or(rep);
        if rep >= self.reps || index >= self.robots {
            return None;
        }
        self.teachers
            .get(rep as usize * self.robots as usize + index as usize)
    }

    /// The most repetitions a run taught by them can have.
    pub fn max_reps(&self) -> u32 {
        if self.rep.is_some() {
            u32::MAX
        } else {
            self.reps
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_caregiver_is_the_robot_of_its_index_in_its_own_or_the_fixed_repetition() {
        let teachers: Vec<Teacher> = (0..6).map(|_| Teacher::default()).collect();
        let own = Tutors::new(PathBuf::new(), 0, "c".into(), None, 3, teachers.clone());
        assert_eq!((own.reps, own.max_reps()), (2, 2));
        let at = |t: &Tutors, rep, index| {
            t.of(rep, index)
                .map(|found| t.teachers.iter().position(|x| Arc::ptr_eq(x, found)))
        };
        assert_eq!(at(&own, 1, 2), Some(Some(5)));
        assert_eq!(at(&own, 2, 0), None, "no third repetition");
        assert_eq!(at(&own, 0, 3), None, "no fourth robot");
        let fixed = Tutors::new(PathBuf::new(), 0, "c".into(), Some(1), 3, teachers);
        assert_eq!(at(&fixed, 7, 0), Some(Some(3)));
        assert_eq!(fixed.max_reps(), u32::MAX);
    }
}
