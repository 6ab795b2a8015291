//! Sharing a run among processes: shard I of N plays one N-th of the run, and the shards'
//! results join into the whole run's.
//!
//! A run's repetitions, listed point by point, condition by condition, repetition by
//! repetition (the later generations of a scenario go with their generation 0), are cut into
//! N runs of consecutive repetitions, as equal as whole repetitions allow. A run with fewer
//! repetitions than shards (one world of 10^6 robots on 8 processes) is cut within its
//! repetitions instead, at caregivers: its caregivers, listed repetition by repetition, are
//! cut into N runs of consecutive caregivers, each with the robots it attends, where no
//! robot meets a caregiver, a robot or an object of another caregiver's, or where the shards
//! talk while they run and send what crosses (see `why_uncut` and [`Shard::talking`]).
//! Every robot's and caregiver's random streams come from its own indexes, so a shard's
//! share is the bytes the whole run would have made of it.

use crate::scenario::{Pairing, Setup, TableScope};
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
    /// Whether the shards talk while they run (MPI ranks; see [`Shard::talking`]).
    talk: bool,
}

/// A shard as stored, before it is checked.
#[derive(Deserialize)]
struct ShardFields {
    index: u32,
    count: u32,
    #[serde(default)]
    talk: bool,
}

impl TryFrom<ShardFields> for Shard {
    type Error = ShardError;

    fn try_from(fields: ShardFields) -> Result<Self, ShardError> {
        let shard = Shard::new(fields.index, fields.count)?;
        Ok(if fields.talk { shard.talking() } else { shard })
    }
}

/// What one world plays: repetitions of one point and condition, each with all its
/// caregivers or, where a repetition is cut among shards, a run of them with their robots.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Part {
    /// Index of the sweep point.
    pub point: usize,
    /// Index of the condition.
    pub condition: usize,
    /// The repetitions (one only where `caregivers` is given).
    pub reps: Range<u32>,
    /// The caregivers of the repetition it holds, with the robots they attend, where it
    /// holds only some (`None`: all of them).
    pub caregivers: Option<Range<u32>>,
}

impl Part {
    /// Repetitions `reps` of `point` and `condition`, with all their caregivers.
    pub fn whole(point: usize, condition: usize, reps: Range<u32>) -> Self {
        Self {
            point,
            condition,
            reps,
            caregivers: None,
        }
    }

    /// The caregivers of each repetition it holds, among those of `setup` (its point's).
    pub fn caregiver_range(&self, setup: &Setup) -> Range<u32> {
        (self.caregivers.clone()).unwrap_or(0..setup.population.caregivers)
    }

    /// Whether its world talks to the worlds of the rest of its repetition while they run
    /// (see [`crate::world::Link`]), `setup` being its point's: it holds only some of the
    /// repetition's caregivers, and robots are re-dealt among them all or contend for their
    /// shared table.
    pub fn talks(&self, setup: &Setup) -> bool {
        self.caregivers.is_some() && crossing(setup).is_some()
    }

    /// Robots in all its repetitions, `setup` being its point's.
    pub fn robots(&self, setup: &Setup) -> u64 {
        let per_rep = match &self.caregivers {
            None => u64::from(setup.population.robots),
            Some(carers) => setup.wards_of(carers.clone()).count() as u64,
        };
        per_rep.saturating_mul(self.reps.len() as u64)
    }

    /// Where it lies among the caregivers of its point and condition, listed repetition by
    /// repetition (`per_rep` caregivers in each).
    pub(super) fn slots(&self, per_rep: u32) -> Range<u64> {
        let at = |rep: u32, carer: u32| u64::from(rep) * u64::from(per_rep) + u64::from(carer);
        match &self.caregivers {
            None => at(self.reps.start, 0)..at(self.reps.end, 0),
            Some(carers) => at(self.reps.start, carers.start)..at(self.reps.start, carers.end),
        }
    }
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.reps.len(), &self.caregivers) {
            (1, None) => write!(f, "repetition {}", self.reps.start),
            (_, None) => write!(f, "repetitions {}", fmt_range(&self.reps)),
            (_, Some(carers)) => write!(
                f,
                "repetition {}, caregivers {}",
                self.reps.start,
                fmt_range(carers)
            ),
        }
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
    /// There are fewer caregivers in the whole run than shards.
    #[error(
        "--shard {index}/{count}: the run has {units} repetition{} in all (points x conditions x reps) and {caregivers} caregivers in them, fewer than {count} shards",
        if *units == 1 { "" } else { "s" }
    )]
    TooMany {
        /// I.
        index: u32,
        /// N.
        count: u32,
        /// Repetitions in the run.
        units: u64,
        /// Caregivers in all its repetitions.
        caregivers: u64,
    },
    /// There are fewer repetitions than shards, and they cannot be cut at caregivers.
    #[error(
        "--shard {index}/{count}: the run has {units} repetition{} in all (points x conditions x reps), fewer than {count} shards, and {} cannot be cut at caregivers: {why}",
        if *units == 1 { "" } else { "s" },
        if *units == 1 { "it" } else { "they" }
    )]
    Uncut {
        /// I.
        index: u32,
        /// N.
        count: u32,
        /// Repetitions in the run.
        units: u64,
        /// Why its repetitions cannot be cut.
        why: &'static str,
    },
}

impl Shard {
    /// The whole run: shard 1 of 1.
    pub const WHOLE: Shard = Shard {
        index: 1,
        count: 1,
        talk: false,
    };

    /// Shard `index` (1-based) of `count`.
    pub fn new(index: u32, count: u32) -> Result<Self, ShardError> {
        if count == 0 || index == 0 || index > count {
            return Err(ShardError::OutOfRange { index, count });
        }
        Ok(Self {
            index,
            count,
            talk: false,
        })
    }

    /// The same shard among shards that talk while they run (MPI ranks): a repetition whose
    /// robots are re-dealt among its caregivers, or contend for its shared table, can be cut
    /// among them too, what crosses from one to another being sent at the step it crosses
    /// (see [`crate::world::Link`]).
    pub fn talking(self) -> Self {
        Self { talk: true, ..self }
    }

    /// Whether the shards talk while they run.
    pub fn talks(self) -> bool {
        self.talk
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

    /// The shard refused where the run of `setups` cannot give every shard a share: fewer
    /// repetitions than shards, and repetitions that cannot be cut or too few caregivers.
    pub fn fitting(self, setups: &[Arc<Setup>]) -> Result<Self, ShardError> {
        let units = units(setups);
        if units >= u64::from(self.count) {
            return Ok(self);
        }
        let (index, count) = (self.index, self.count);
        if let Some(why) = firsts(setups).find_map(|(_, s)| why_uncut(s, self.talk)) {
            return Err(ShardError::Uncut {
                index,
                count,
                units,
                why,
            });
        }
        let caregivers = caregiver_units(setups);
        if caregivers < u64::from(count) {
            return Err(ShardError::TooMany {
                index,
                count,
                units,
                caregivers,
            });
        }
        Ok(self)
    }

    /// What this shard plays of each generation-0 point and condition of `setups`, in the
    /// run's order: whole repetitions where the run has at least as many as shards, runs of
    /// caregivers otherwise (see the module's documentation).
    pub fn parts(self, setups: &[Arc<Setup>]) -> Vec<Part> {
        let cut_reps = units(setups) >= u64::from(self.count)
            || firsts(setups).any(|(_, s)| why_uncut(s, self.talk).is_some());
        if cut_reps {
            self.by_reps(setups)
        } else {
            self.by_caregivers(setups)
        }
    }

    /// The share `[from, to)` of `total` things, for this shard.
    fn share(self, total: u64) -> (u64, u64) {
        let cut = |i: u32| (u128::from(i) * u128::from(total) / u128::from(self.count)) as u64;
        (cut(self.index - 1), cut(self.index))
    }

    fn by_reps(self, setups: &[Arc<Setup>]) -> Vec<Part> {
        let (from, to) = self.share(units(setups));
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
                    let reps = (start - offset) as u32..(end - offset) as u32;
                    out.push(Part::whole(p, c, reps));
                }
                offset += reps;
            }
        }
        out
    }

    fn by_caregivers(self, setups: &[Arc<Setup>]) -> Vec<Part> {
        let (from, to) = self.share(caregiver_units(setups));
        let mut out: Vec<Part> = Vec::new();
        let mut offset = 0u64;
        for (p, setup) in firsts(setups) {
            let per_rep = setup.population.caregivers;
            for c in 0..setup.conditions.len() {
                for rep in 0..setup.reps {
                    let end = offset + u64::from(per_rep);
                    let (start, stop) = (from.clamp(offset, end), to.clamp(offset, end));
                    if start < stop {
                        let carers = (start - offset) as u32..(stop - offset) as u32;
                        let whole = carers.len() as u32 == per_rep;
                        match out.last_mut() {
                            Some(last)
                                if whole
                                    && last.caregivers.is_none()
                                    && (last.point, last.condition, last.reps.end)
                                        == (p, c, rep) =>
                            {
                                last.reps.end += 1;
                            }
                            _ => out.push(Part {
                                point: p,
                                condition: c,
                                reps: rep..rep + 1,
                                caregivers: (!whole).then_some(carers),
                            }),
                        }
                    }
                    offset = end;
                }
            }
        }
        out
    }

    /// What this shard plays of every point and condition of `setups`, a later generation's
    /// being its generation 0's, sorted by point, condition and first repetition.
    pub fn parts_of_every_point(self, setups: &[Arc<Setup>]) -> Vec<Part> {
        let mut out = Vec::new();
        for part in self.parts(setups) {
            let count = setups[part.point].generation.map_or(1, |g| g.count) as usize;
            let first = part.point;
            out.extend((first..first + count).map(|point| Part {
                point,
                ..part.clone()
            }));
        }
        out.sort_by_key(order_key);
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

/// Why the repetitions of `setup` cannot be cut at caregivers among shards that `talk` or
/// not, where something in them crosses from one caregiver's robots to another's and the
/// shards cannot send it; `None` where each caregiver with its robots is a world of its own,
/// or what crosses can be sent.
fn why_uncut(setup: &Setup, talk: bool) -> Option<&'static str> {
    if setup.generation.is_some() {
        Some("its generations' robots are taught by the robots of a whole earlier repetition")
    } else {
        crossing(setup).filter(|_| !talk)
    }
}

/// What passes from one caregiver's robots to another's in a repetition of `setup` that
/// shards that talk can send ([`crate::world::Link`]); `None` where nothing does.
fn crossing(setup: &Setup) -> Option<&'static str> {
    let population = &setup.population;
    if matches!(population.pairing, Pairing::Reshuffle { .. }) {
        Some("its robots are dealt anew among all the caregivers of their repetition (Reshuffle)")
    } else if population.table == TableScope::Shared && population.in_use_steps > 0 {
        Some("its robots contend for the objects of one shared table (in_use_steps)")
    } else {
        None
    }
}

/// The key worlds are sorted by: point, condition, first repetition, first caregiver.
pub(super) fn order_key(part: &Part) -> (usize, usize, u32, u32) {
    let first = part.caregivers.as_ref().map_or(0, |c| c.start);
    (part.point, part.condition, part.reps.start, first)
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

/// Caregivers in every repetition of every generation-0 point and condition of `setups`.
fn caregiver_units(setups: &[Arc<Setup>]) -> u64 {
    firsts(setups)
        .map(|(_, s)| {
            u64::from(s.reps) * s.conditions.len() as u64 * u64::from(s.population.caregivers)
        })
        .sum()
}

/// "3" or "3 to 5".
pub(super) fn fmt_range(range: &Range<u32>) -> String {
    if range.len() == 1 {
        range.start.to_string()
    } else {
        format!("{} to {}", range.start, range.end - 1)
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    fn loaded(file: &str) -> Setup {
        crate::scenario::load(std::path::Path::new(file)).expect("a bundled scenario")
    }

    /// Points of `reps` repetitions each of `setup`.
    fn points(setup: &Setup, reps: &[u32]) -> Vec<Arc<Setup>> {
        let point = |reps| {
            Arc::new(Setup {
                reps,
                ..setup.clone()
            })
        };
        reps.iter().map(|&reps| point(reps)).collect()
    }

    /// Points of `reps` repetitions each of the paper's vocabulary scenario (one caregiver).
    pub(in crate::experiment) fn setups(reps: &[u32]) -> Vec<Arc<Setup>> {
        points(&loaded("scenarios/paper_vocabulary.ron"), reps)
    }

    /// Points of `reps` repetitions each of a population of `robots` robots and `caregivers`
    /// caregivers.
    pub(in crate::experiment) fn populations(
        reps: &[u32],
        robots: u32,
        caregivers: u32,
    ) -> Vec<Arc<Setup>> {
        let mut setup = loaded("scenarios/population_100k.ron");
        (setup.population.robots, setup.population.caregivers) = (robots, caregivers);
        points(&setup, reps)
    }

    pub(in crate::experiment) fn cut(point: usize, rep: u32, caregivers: Range<u32>) -> Part {
        Part {
            point,
            condition: 0,
            reps: rep..rep + 1,
            caregivers: Some(caregivers),
        }
    }

    #[test]
    fn shards_read_as_i_of_n() {
        assert_eq!("2/4".parse(), Shard::new(2, 4));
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
            postcard::from_bytes::<Shard>(&good).ok(),
            Shard::new(2, 3).ok()
        );
    }

    #[test]
    fn a_shard_gets_consecutive_repetitions_across_points_and_conditions() {
        // Two points of 3 repetitions and two conditions each: 12 repetitions, 3 shards of 4.
        let setups = setups(&[3, 3]);
        let shard = |i| Shard::new(i, 3).unwrap().parts(&setups);
        assert_eq!(
            shard(1),
            vec![Part::whole(0, 0, 0..3), Part::whole(0, 1, 0..1)]
        );
        assert_eq!(
            shard(2),
            vec![Part::whole(0, 1, 1..3), Part::whole(1, 0, 0..2)]
        );
        assert_eq!(
            shard(3),
            vec![Part::whole(1, 0, 2..3), Part::whole(1, 1, 0..3)]
        );
        assert_eq!(Shard::WHOLE.parts(&setups).len(), 4);
    }

    #[test]
    fn fewer_repetitions_than_shards_are_cut_at_caregivers() {
        let one = populations(&[1], 100, 10);
        let shard = |setups: &[Arc<Setup>], i, n| Shard::new(i, n).unwrap().parts(setups);
        let cuts: Vec<Vec<Part>> = (1..=4).map(|i| shard(&one, i, 4)).collect();
        assert_eq!(
            cuts,
            [
                vec![cut(0, 0, 0..2)],
                vec![cut(0, 0, 2..5)],
                vec![cut(0, 0, 5..7)],
                vec![cut(0, 0, 7..10)]
            ]
        );
        // Two repetitions of 10 caregivers on 3 shards: 20 caregivers, cut at 6 and 13.
        let two = populations(&[2], 100, 10);
        assert_eq!(shard(&two, 1, 3), [cut(0, 0, 0..6)]);
        assert_eq!(shard(&two, 2, 3), [cut(0, 0, 6..10), cut(0, 1, 0..3)]);
        assert_eq!(shard(&two, 3, 3), [cut(0, 1, 3..10)]);
        // A part holds the robots its caregivers attend: 10 each here.
        assert_eq!(cut(0, 0, 2..5).robots(&one[0]), 30);
        assert_eq!(
            cut(0, 0, 2..5).to_string(),
            "repetition 0, caregivers 2 to 4"
        );
        // Three repetitions on two shards are cut at repetitions, as ever.
        let three = populations(&[3], 100, 10);
        assert_eq!(shard(&three, 2, 2), [Part::whole(0, 0, 1..3)]);
    }

    #[test]
    fn more_shards_than_caregivers_or_uncuttable_runs_are_refused() {
        let setups = setups(&[1]);
        assert!(Shard::new(2, 2).unwrap().fitting(&setups).is_ok());
        assert_eq!(
            Shard::new(1, 3).unwrap().fitting(&setups),
            Err(ShardError::TooMany {
                index: 1,
                count: 3,
                units: 2,
                caregivers: 2
            })
        );
        let mut redealt = (*populations(&[1], 100, 10)[0]).clone();
        redealt.population.pairing = Pairing::Reshuffle { every: 10 };
        let refused = Shard::new(1, 2).unwrap().fitting(&[Arc::new(redealt)]);
        assert!(
            matches!(refused, Err(ShardError::Uncut { units: 1, why, .. }) if why.contains("Reshuffle")),
            "{refused:?}"
        );
        let mut contested = (*populations(&[1], 100, 10)[0]).clone();
        contested.population.in_use_steps = 3;
        let refused = Shard::new(1, 2).unwrap().fitting(&[Arc::new(contested)]);
        assert!(
            matches!(refused, Err(ShardError::Uncut { .. })),
            "{refused:?}"
        );
    }
}
