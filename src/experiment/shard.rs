//! Sharing a run among processes: shard I of N plays one N-th of the repetitions, and the
//! shards' results join into the whole run's.
//!
//! A run's repetitions, listed point by point, condition by condition, repetition by
//! repetition (the later generations of a scenario go with their generation 0), are cut into
//! N runs of consecutive repetitions, as equal as whole repetitions allow. Every repetition's
//! random streams come from its own indexes, so a shard's repetitions are the bytes the whole
//! run would have made of them.

use super::WorldResults;
use crate::scenario::Setup;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::Range;
use std::str::FromStr;
use std::sync::Arc;
use thiserror::Error;

/// Shard `index` of `count` equal shares of a run (`--shard I/N`, or an MPI rank); read back
/// only where 1 <= index <= count.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "ShardFields")]
pub struct Shard {
    index: u32,
    count: u32,
}

/// A shard as stored, before it is checked.
#[derive(Deserialize)]
struct ShardFields {
    index: u32,
    count: u32,
}

impl TryFrom<ShardFields> for Shard {
    type Error = ShardError;

    fn try_from(fields: ShardFields) -> Result<Self, ShardError> {
        Shard::new(fields.index, fields.count)
    }
}

/// Why a shard cannot be had.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum ShardError {
    /// The text is not `I/N`.
    #[error("{0:?} is not I/N (shard I of N, both whole numbers: 1/4 to 4/4)")]
    Syntax(String),
    /// I or N is out of range.
    #[error("shard {index}/{count}: I runs from 1 to N, and N is at least 1")]
    OutOfRange {
        /// I.
        index: u32,
        /// N.
        count: u32,
    },
    /// There are fewer repetitions than shards.
    #[error(
        "--shard {index}/{count}: the run has {units} repetition{} in all (points x conditions x reps), fewer than {count} shards",
        if *units == 1 { "" } else { "s" }
    )]
    TooMany {
        /// I.
        index: u32,
        /// N.
        count: u32,
        /// Repetitions in the run.
        units: u64,
    },
}

impl Shard {
    /// The whole run: shard 1 of 1.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Shard `index` (1-based) of `count`.
    pub fn new(index: u32, count: u32) -> Result<Self, ShardError> {
        if count == 0 || index == 0 || index > count {
            return Err(ShardError::OutOfRange { index, count });
        }
        Ok(Self { index, count })
    }

    /// I, from 1 to [`Shard::count`].
    pub fn index(self) -> u32 {
        self.index
    }

    /// N, at least 1.
    pub fn count(self) -> u32 {
        self.count
    }

    /// Whether this is the whole run.
    pub fn is_whole(self) -> bool {
        self.count == 1
    }

    /// The shard refused where the run of `setups` has fewer repetitions than shards, so
    /// that every shard has some.
    pub fn fitting(self, setups: &[Arc<Setup>]) -> Result<Self, ShardError> {
        let units = units(setups);
        if units < u64::from(self.count) {
            return Err(ShardError::TooMany {
                index: self.index,
                count: self.count,
                units,
            });
        }
        Ok(self)
    }

    /// The repetitions this shard plays of each generation-0 point and condition of
    /// `setups`: (point, condition, repetitions), none empty, in the run's order.
    pub fn reps(self, setups: &[Arc<Setup>]) -> Vec<(usize, usize, Range<u32>)> {
        let total = u128::from(units(setups));
        let cut = |i: u32| (u128::from(i) * total / u128::from(self.count)) as u64;
        let (from, to) = (cut(self.index - 1), cut(self.index));
        let mut out = Vec::new();
        let mut offset = 0u64;
        for (p, setup) in firsts(setups) {
            for c in 0..setup.conditions.len() {
                let reps = u64::from(setup.reps);
                let (start, end) = (
                    from.clamp(offset, offset + reps),
                    to.clamp(offset, offset + reps),
                );
                if start < end {
                    out.push((p, c, (start - offset) as u32..(end - offset) as u32));
                }
                offset += reps;
            }
        }
        out
    }

    /// The repetitions this shard plays of every point and condition of `setups`, a later
    /// generation's being its generation 0's.
    pub fn reps_of_every_point(self, setups: &[Arc<Setup>]) -> Vec<(usize, usize, Range<u32>)> {
        let mut out = Vec::new();
        for (p, c, reps) in self.reps(setups) {
            let count = setups[p].generation.map_or(1, |g| g.count) as usize;
            out.extend((p..p + count).map(|point| (point, c, reps.clone())));
        }
        out.sort_by_key(|(p, c, reps)| (*p, *c, reps.start));
        out
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    fn from_str(text: &str) -> Result<Self, ShardError> {
        let syntax = || ShardError::Syntax(text.to_owned());
        let (index, count) = text.split_once('/').ok_or_else(syntax)?;
        let number = |s: &str| s.trim().parse::<u32>().map_err(|_| syntax());
        Shard::new(number(index)?, number(count)?)
    }
}

/// The generation-0 points of `setups` (the points that are not a later generation).
fn firsts(setups: &[Arc<Setup>]) -> impl Iterator<Item = (usize, &Arc<Setup>)> {
    (setups.iter().enumerate()).filter(|(_, s)| s.generation.is_none_or(|g| g.index == 0))
}

/// Repetitions of every generation-0 point and condition of `setups`.
fn units(setups: &[Arc<Setup>]) -> u64 {
    firsts(setups)
        .map(|(_, s)| u64::from(s.reps) * s.conditions.len() as u64)
        .sum()
}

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
    /// Repetitions missing or given twice.
    #[error(
        "point {point}, condition {condition}: repetitions {} are {}",
        fmt_range(.reps),
        if *.twice { "given twice" } else { "missing" }
    )]
    Coverage {
        /// The point.
        point: usize,
        /// The condition.
        condition: usize,
        /// The repetitions.
        reps: Range<u32>,
        /// Given twice rather than missing.
        twice: bool,
    },
}

fn fmt_range(reps: &Range<u32>) -> String {
    if reps.len() == 1 {
        reps.start.to_string()
    } else {
        format!("{} to {}", reps.start, reps.end - 1)
    }
}

/// A world's results with where they belong: (point, condition, repetitions, results).
pub type PlacedWorld = (usize, usize, Range<u32>, WorldResults);

/// The results of `shard` of a run of `setups` as one world per point and condition it
/// played, from the results [`super::run_points`] gave for it.
pub fn worlds_of(
    shard: Shard,
    setups: &[Arc<Setup>],
    mut results: Vec<Vec<WorldResults>>,
) -> Vec<PlacedWorld> {
    (shard.reps_of_every_point(setups).into_iter())
        .map(|(p, c, reps)| (p, c, reps, std::mem::take(&mut results[p][c])))
        .collect()
}

/// Sorts the worlds of a run of `setups` by point, condition and first repetition, and
/// refuses them unless they hold every repetition of every point and condition once.
pub fn order(setups: &[Arc<Setup>], worlds: &mut [PlacedWorld]) -> Result<(), JoinError> {
    worlds.sort_by_key(|(p, c, reps, _)| (*p, *c, reps.start));
    let mut next: Vec<Vec<u32>> = setups.iter().map(|s| vec![0; s.conditions.len()]).collect();
    for (point, condition, reps, _) in worlds.iter() {
        let (point, condition, reps) = (*point, *condition, reps.clone());
        let Some(at) = next.get_mut(point).and_then(|p| p.get_mut(condition)) else {
            return Err(JoinError::Unknown { point, condition });
        };
        if reps.start != *at {
            let twice = reps.start < *at;
            let reps = if twice {
                reps.start..reps.end.min(*at)
            } else {
                *at..reps.start
            };
            return Err(JoinError::Coverage {
                point,
                condition,
                reps,
                twice,
            });
        }
        *at = reps.end;
    }
    for (point, (setup, next)) in setups.iter().zip(&next).enumerate() {
        if let Some((condition, &at)) = next.iter().enumerate().find(|(_, at)| **at < setup.reps) {
            return Err(JoinError::Coverage {
                point,
                condition,
                reps: at..setup.reps,
                twice: false,
            });
        }
    }
    Ok(())
}

/// The results of a whole run of `setups`, per point then per condition in (rep, index) order,
/// from the worlds of its shards, each as (point, condition, repetitions, results), in any
/// order; refused unless they hold every repetition once.
pub fn join(
    setups: &[Arc<Setup>],
    mut worlds: Vec<PlacedWorld>,
) -> Result<Vec<Vec<WorldResults>>, JoinError> {
    order(setups, &mut worlds)?;
    let mut out: Vec<Vec<WorldResults>> = setups
        .iter()
        .map(|s| vec![WorldResults::default(); s.conditions.len()])
        .collect();
    for (point, condition, _, results) in worlds {
        out[point][condition].extend(results);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn setups(reps: &[u32]) -> Vec<Arc<Setup>> {
        let setup = crate::scenario::load(std::path::Path::new("scenarios/paper_vocabulary.ron"))
            .expect("a bundled scenario");
        reps.iter()
            .map(|&reps| {
                Arc::new(Setup {
                    reps,
                    ..setup.clone()
                })
            })
            .collect()
    }

    #[test]
    fn shards_read_as_i_of_n() {
        assert_eq!("2/4".parse(), Ok(Shard { index: 2, count: 4 }));
        assert_eq!(Shard::new(2, 4).map(|s| s.to_string()), Ok("2/4".into()));
        for bad in ["0/4", "5/4", "1/0"] {
            assert!(matches!(
                bad.parse::<Shard>(),
                Err(ShardError::OutOfRange { .. })
            ));
        }
        for bad in ["2", "a/4", "2/4/1", "-1/4", ""] {
            assert_eq!(bad.parse::<Shard>(), Err(ShardError::Syntax(bad.into())));
        }
    }

    #[test]
    fn a_stored_shard_out_of_range_is_refused() {
        let stored = postcard::to_allocvec(&(3u32, 2u32)).unwrap();
        assert!(postcard::from_bytes::<Shard>(&stored).is_err());
        let good = postcard::to_allocvec(&Shard::new(2, 3).unwrap()).unwrap();
        assert_eq!(
            postcard::from_bytes::<Shard>(&good),
            Ok(Shard { index: 2, count: 3 })
        );
    }

    #[test]
    fn a_shard_gets_consecutive_repetitions_across_points_and_conditions() {
        // Two points of 3 repetitions and two conditions each: 12 repetitions, 3 shards of 4.
        let setups = setups(&[3, 3]);
        let shard = |i| Shard::new(i, 3).unwrap().reps(&setups);
        assert_eq!(shard(1), vec![(0, 0, 0..3), (0, 1, 0..1)]);
        assert_eq!(shard(2), vec![(0, 1, 1..3), (1, 0, 0..2)]);
        assert_eq!(shard(3), vec![(1, 0, 2..3), (1, 1, 0..3)]);
        assert_eq!(Shard::WHOLE.reps(&setups).len(), 4);
    }

    #[test]
    fn more_shards_than_repetitions_are_refused() {
        let setups = setups(&[1]);
        assert!(Shard::new(2, 2).unwrap().fitting(&setups).is_ok());
        assert_eq!(
            Shard::new(1, 3).unwrap().fitting(&setups),
            Err(ShardError::TooMany {
                index: 1,
                count: 3,
                units: 2
            })
        );
    }

    fn results(reps: Range<u32>) -> WorldResults {
        WorldResults {
            caregivers: reps
                .map(|rep| crate::experiment::CaregiverResult {
                    id: crate::world::CaregiverId { rep, index: 0 },
                    served: 0,
                    peak: 0,
                    from_memory: 0,
                    misled: 0,
                    steps: 0,
                })
                .collect(),
            ..WorldResults::default()
        }
    }

    #[test]
    fn joining_refuses_gaps_and_repeats() {
        let setups = setups(&[4]);
        let world = |c, reps: Range<u32>| (0, c, reps.clone(), results(reps));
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
                reps: 1..2,
                twice: false
            })
        );
        let twice = vec![world(1, 0..4), world(0, 0..3), world(0, 2..4)];
        assert_eq!(
            join(&setups, twice).unwrap_err().to_string(),
            "point 0, condition 0: repetitions 2 are given twice"
        );
        let short = vec![world(1, 0..4), world(0, 0..3)];
        assert_eq!(
            join(&setups, short).unwrap_err().to_string(),
            "point 0, condition 0: repetitions 3 are missing"
        );
        let unknown = vec![world(2, 0..4)];
        assert!(matches!(
            join(&setups, unknown),
            Err(JoinError::Unknown { .. })
        ));
    }

    proptest! {
        #[test]
        fn the_shards_of_a_run_play_each_repetition_once(
            reps in proptest::collection::vec(1u32..40, 1..4),
            count in 1u32..12,
        ) {
            let setups = setups(&reps);
            prop_assume!(Shard::new(1, count).unwrap().fitting(&setups).is_ok());
            let mut all: Vec<(usize, usize, Range<u32>, WorldResults)> = Vec::new();
            let mut sizes = Vec::new();
            for i in 1..=count {
                let mine = Shard::new(i, count).unwrap().reps(&setups);
                prop_assert!(!mine.is_empty());
                sizes.push(mine.iter().map(|(_, _, r)| r.len()).sum::<usize>());
                all.extend(mine.into_iter().map(|(p, c, r)| (p, c, r.clone(), results(r))));
            }
            prop_assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1);
            let joined = join(&setups, all).unwrap();
            for (point, conditions) in joined.iter().enumerate() {
                for condition in conditions {
                    let played: Vec<u32> = condition.caregivers.iter().map(|c| c.id.rep).collect();
                    prop_assert_eq!(played, (0..reps[point]).collect::<Vec<_>>());
                }
            }
        }
    }
}
