//! Joining the shards of a run: each world's results placed by what it played, checked to
//! hold every caregiver of every repetition once, and put together as the whole run's.

use super::WorldResults;
use super::shard::{Part, Shard, fmt_range, order_key};
use crate::scenario::Setup;
use std::ops::Range;
use std::sync::Arc;
use thiserror::Error;

/// Why the shards' results do not join into a whole run.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum JoinError {
    /// A point or condition that the run does not have.
    #[error("results of point {point}, condition {condition}, which the run does not have")]
    Unknown {
        /// The point.
        point: usize,
        /// The condition.
        condition: usize,
    },
    /// A world that holds nothing, repetitions past the run's, caregivers past a
    /// repetition's, or some caregivers of several repetitions.
    #[error("point {point}, condition {condition}: a world of {part}, which the run cannot have")]
    Malformed {
        /// The point.
        point: usize,
        /// The condition.
        condition: usize,
        /// What the world says it played.
        part: String,
    },
    /// Repetitions, or caregivers of a repetition, missing or given twice.
    #[error(
        "point {point}, condition {condition}: {what} {}",
        if *.twice { "given twice" } else { "missing" }
    )]
    Coverage {
        /// The point.
        point: usize,
        /// The condition.
        condition: usize,
        /// The repetitions, or the caregivers of some, with "is" or "are".
        what: String,
        /// Given twice rather than missing.
        twice: bool,
    },
}

/// The caregivers `slots` (not empty) of a point and condition, `per_rep` (at least 1) per
/// repetition, in words with their verb: "repetitions 2 to 3 are", "repetition 0, caregivers
/// 5 to 9 and repetition 1 are".
fn fmt_slots(slots: Range<u64>, per_rep: u32) -> String {
    let per = u64::from(per_rep);
    let mut pieces = Vec::new();
    let mut at = slots.start;
    while at < slots.end {
        let rep = at / per;
        if at.is_multiple_of(per) && slots.end >= at + per {
            // Whole repetitions, as many as the slots hold.
            let last = slots.end / per;
            pieces.push((false, rep as u32..last as u32));
            at = last * per;
        } else {
            let end = slots.end.min((rep + 1) * per);
            pieces.push((true, (at - rep * per) as u32..(end - rep * per) as u32));
            at = end;
        }
    }
    let mut words = Vec::new();
    let mut rep = slots.start / per;
    for (cut, range) in &pieces {
        words.push(match (cut, range.len()) {
            (true, 1) => format!("repetition {rep}, caregiver {}", range.start),
            (true, _) => format!("repetition {rep}, caregivers {}", fmt_range(range)),
            (false, 1) => format!("repetition {}", range.start),
            (false, _) => format!("repetitions {}", fmt_range(range)),
        });
        rep = match cut {
            true => rep + 1,
            false => u64::from(range.end),
        };
    }
    let one = pieces.len() == 1 && pieces[0].1.len() == 1;
    format!("{} {}", words.join(" and "), if one { "is" } else { "are" })
}

/// A world's results with what it played.
pub type PlacedWorld = (Part, WorldResults);

/// The results of `shard` of a run of `setups` as one world per part it played, from the
/// results [`super::run_points`] gave for it.
pub fn worlds_of(
    shard: Shard,
    setups: &[Arc<Setup>],
    mut results: Vec<Vec<WorldResults>>,
) -> Vec<PlacedWorld> {
    (shard.parts_of_every_point(setups).into_iter())
        .map(|part| {
            let results = results[part.point][part.condition].take_reps(part.reps.end);
            (part, results)
        })
        .collect()
}

/// Sorts the worlds of a run of `setups` by point, condition, first repetition and first
/// caregiver, and refuses them unless each is a part the run can have and together they hold
/// every caregiver of every repetition of every point and condition once.
pub fn order(setups: &[Arc<Setup>], worlds: &mut [PlacedWorld]) -> Result<(), JoinError> {
    worlds.sort_by_key(|(part, _)| order_key(part));
    let mut next: Vec<Vec<u64>> = setups.iter().map(|s| vec![0; s.conditions.len()]).collect();
    for (part, _) in worlds.iter() {
        let (point, condition) = (part.point, part.condition);
        let Some(at) = next.get_mut(point).and_then(|p| p.get_mut(condition)) else {
            return Err(JoinError::Unknown { point, condition });
        };
        let setup = &setups[point];
        let per_rep = setup.population.caregivers;
        let fits = match &part.caregivers {
            None => !part.reps.is_empty() && part.reps.end <= setup.reps,
            Some(carers) => {
                part.reps.len() == 1
                    && part.reps.end <= setup.reps
                    && !carers.is_empty()
                    && carers.end <= per_rep
            }
        };
        if !fits {
            let part = part.to_string();
            return Err(JoinError::Malformed {
                point,
                condition,
                part,
            });
        }
        let slots = part.slots(per_rep);
        if slots.start != *at {
            let twice = slots.start < *at;
            let gap = if twice {
                slots.start..slots.end.min(*at)
            } else {
                *at..slots.start
            };
            return Err(JoinError::Coverage {
                point,
                condition,
                what: fmt_slots(gap, per_rep),
                twice,
            });
        }
        *at = slots.end;
    }
    for (point, (setup, next)) in setups.iter().zip(&next).enumerate() {
        let per_rep = setup.population.caregivers;
        let end = u64::from(setup.reps) * u64::from(per_rep);
        if let Some((condition, &at)) = next.iter().enumerate().find(|(_, at)| **at < end) {
            return Err(JoinError::Coverage {
                point,
                condition,
                what: fmt_slots(at..end, per_rep),
                twice: false,
            });
        }
    }
    Ok(())
}

/// The results of a whole run of `setups`, per point then per condition in (rep, index) order,
/// from the worlds of its shards, in any order; refused unless they hold every caregiver of
/// every repetition once. The caregivers of a repetition cut among shards are given the steps
/// of the longest of its worlds, as its one world would have run.
pub fn join(
    setups: &[Arc<Setup>],
    mut worlds: Vec<PlacedWorld>,
) -> Result<Vec<Vec<WorldResults>>, JoinError> {
    order(setups, &mut worlds)?;
    let mut out: Vec<Vec<WorldResults>> = setups
        .iter()
        .map(|s| vec![WorldResults::default(); s.conditions.len()])
        .collect();
    let mut cut = false;
    for (part, results) in worlds {
        cut |= part.caregivers.is_some();
        out[part.point][part.condition].extend(results);
    }
    if cut {
        out.iter_mut().flatten().for_each(WorldResults::rejoin);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::shard::tests::{cut, populations, setups};
    use crate::experiment::{CaregiverResult, RobotResult};
    use crate::world::{CaregiverId, RobotId};
    use proptest::prelude::*;

    /// The results of `part` of `setup`: a robot with no steps for each robot it holds, a
    /// caregiver for each caregiver, whose steps are `steps`.
    fn results(setup: &Setup, part: &Part, steps: u32) -> WorldResults {
        let carers = part.caregiver_range(setup);
        let mut out = WorldResults::default();
        for rep in part.reps.clone() {
            out.caregivers
                .extend(carers.clone().map(|index| CaregiverResult {
                    id: CaregiverId { rep, index },
                    served: 0,
                    peak: 0,
                    from_memory: 0,
                    misled: 0,
                    steps,
                }));
            out.robots.extend(
                (setup.wards_of(carers.clone()))
                    .map(|index| RobotResult::blank(RobotId { rep, index })),
            );
        }
        out
    }

    #[test]
    fn joining_refuses_gaps_and_repeats() {
        let setups = setups(&[4]);
        let world = |c, reps: Range<u32>| {
            let part = Part::whole(0, c, reps);
            let results = results(&setups[0], &part, 0);
            (part, results)
        };
        let whole = vec![world(1, 0..4), world(0, 2..4), world(0, 0..2)];
        let joined = join(&setups, whole).unwrap();
        let reps: Vec<u32> = joined[0][0].caregivers.iter().map(|c| c.id.rep).collect();
        assert_eq!(reps, [0, 1, 2, 3]);
        let gap = vec![world(1, 0..4), world(0, 0..1), world(0, 2..4)];
        assert_eq!(
            join(&setups, gap),
            Err(JoinError::Coverage {
                point: 0,
                condition: 0,
                what: "repetition 1 is".into(),
                twice: false
            })
        );
        let twice = vec![world(1, 0..4), world(0, 0..3), world(0, 2..4)];
        assert_eq!(
            join(&setups, twice).unwrap_err().to_string(),
            "point 0, condition 0: repetition 2 is given twice"
        );
        let short = vec![world(1, 0..4), world(0, 0..2)];
        assert_eq!(
            join(&setups, short).unwrap_err().to_string(),
            "point 0, condition 0: repetitions 2 to 3 are missing"
        );
        let unknown = vec![world(2, 0..4)];
        assert!(matches!(
            join(&setups, unknown),
            Err(JoinError::Unknown { .. })
        ));
    }

    #[test]
    fn joining_refuses_missing_and_repeated_caregivers() {
        let setups = populations(&[1], 100, 10);
        let world = |caregivers: Range<u32>| {
            let part = cut(0, 0, caregivers);
            let results = results(&setups[0], &part, 0);
            (part, results)
        };
        let gap = vec![world(0..4), world(5..10)];
        assert_eq!(
            join(&setups, gap).unwrap_err().to_string(),
            "point 0, condition 0: repetition 0, caregiver 4 is missing"
        );
        let twice = vec![world(0..4), world(2..10)];
        assert_eq!(
            join(&setups, twice).unwrap_err().to_string(),
            "point 0, condition 0: repetition 0, caregivers 2 to 3 are given twice"
        );
        let short = vec![world(0..4)];
        assert_eq!(
            join(&setups, short).unwrap_err().to_string(),
            "point 0, condition 0: repetition 0, caregivers 4 to 9 are missing"
        );
    }

    #[test]
    fn worlds_the_run_cannot_have_are_refused() {
        let setups = populations(&[2], 100, 10);
        let two_reps = Part {
            reps: 0..2,
            ..cut(0, 0, 0..3)
        };
        let past = cut(0, 0, 5..12);
        let empty = Part::whole(0, 0, 1..1);
        for part in [two_reps, past, empty] {
            let refused = join(&setups, vec![(part.clone(), WorldResults::default())]);
            assert!(
                matches!(refused, Err(JoinError::Malformed { .. })),
                "{part:?}: {refused:?}"
            );
        }
    }

    #[test]
    fn gaps_are_said_repetition_by_repetition() {
        assert_eq!(fmt_slots(4..5, 10), "repetition 0, caregiver 4 is");
        assert_eq!(fmt_slots(10..30, 10), "repetitions 1 to 2 are");
        assert_eq!(
            fmt_slots(10..25, 10),
            "repetition 1 and repetition 2, caregivers 0 to 4 are"
        );
        assert_eq!(
            fmt_slots(5..25, 10),
            "repetition 0, caregivers 5 to 9 and repetition 1 and repetition 2, caregivers 0 to 4 are"
        );
    }

    #[test]
    fn a_cut_repetition_joins_with_the_steps_of_its_longest_part() {
        let setups = populations(&[1], 100, 10);
        let (a, b) = (cut(0, 0, 0..4), cut(0, 0, 4..10));
        let worlds = vec![
            (b.clone(), results(&setups[0], &b, 7)),
            (a.clone(), results(&setups[0], &a, 9)),
        ];
        let joined = join(&setups, worlds).unwrap();
        let steps: Vec<u32> = joined[0][0].caregivers.iter().map(|c| c.steps).collect();
        assert_eq!(steps, [9; 10]);
    }

    proptest! {
        #[test]
        fn the_shards_of_a_run_play_each_robot_once(
            reps in proptest::collection::vec(1u32..6, 1..4),
            caregivers in 1u32..12,
            per_caregiver in 1u32..4,
            count in 1u32..40,
        ) {
            let setups = populations(&reps, caregivers * per_caregiver + 1, caregivers);
            prop_assume!(Shard::new(1, count).unwrap().fitting(&setups).is_ok());
            let by_caregivers = count > reps.iter().sum::<u32>();
            let mut all: Vec<PlacedWorld> = Vec::new();
            let mut sizes = Vec::new();
            for i in 1..=count {
                let mine = Shard::new(i, count).unwrap().parts(&setups);
                prop_assert!(!mine.is_empty());
                let size = |p: &Part| match by_caregivers {
                    true => p.reps.len() * p.caregiver_range(&setups[p.point]).len(),
                    false => p.reps.len(),
                };
                sizes.push(mine.iter().map(size).sum::<usize>());
                for part in mine {
                    let results = results(&setups[part.point], &part, 0);
                    all.push((part, results));
                }
            }
            prop_assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1);
            let joined = join(&setups, all).unwrap();
            for (point, conditions) in joined.iter().enumerate() {
                let population = &setups[point].population;
                let robots: Vec<RobotId> = (0..reps[point])
                    .flat_map(|rep| (0..population.robots).map(move |index| RobotId { rep, index }))
                    .collect();
                for condition in conditions {
                    let played: Vec<RobotId> = condition.robots.iter().map(|r| r.id).collect();
                    prop_assert_eq!(&played, &robots);
                    let carers = condition.caregivers.len() as u32;
                    prop_assert_eq!(carers, reps[point] * population.caregivers);
                }
            }
        }
    }
}
