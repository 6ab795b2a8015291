//! Generations, one after another on the same repetitions: the robots of each teach the next
//! (see [`crate::teacher`]), and each generation is measured against the one that taught it
//! and against generation 0.

use super::{Batch, Finished, WorldResults};
use crate::lexicon::{WordId, WordKind};
use crate::scenario::Setup;
use crate::teacher::Teacher;
use crate::world::{CaredBy, CaregiverId, Lexicon, RobotId};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::ops::Range;
use std::sync::Arc;

/// How a robot of a generation speaks, and how far that is its teacher's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lineage {
    /// Its word for each object, by object index (see [`Teacher::new`]).
    pub names: Vec<Option<WordId>>,
    /// Words of its lexicon that are neither real names nor verbs: proto-words it learned as
    /// an object's name from a robot.
    pub others: u32,
    /// Share of the objects either it or its teacher has a word for on which the two use the
    /// same word; none where it had no robot for teacher, or neither has a word.
    pub teacher_words: Option<f64>,
    /// Share of the gestures either it or its teacher has a verb for on which the two use the
    /// same verb; none where it had no robot for teacher, or neither has a verb.
    pub teacher_verbs: Option<f64>,
}

/// A repetition's vocabulary in one generation, as a population.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RepLineage {
    /// The repetition.
    pub rep: u32,
    /// Share of the words generation 0's robots of this repetition used for objects that
    /// some robot of this generation still uses for an object; none where generation 0 had
    /// no such word.
    pub founders_kept: Option<f64>,
    /// How shared its words are: for each object, the share of its robots that use the
    /// repetition's most common word for it (robots without a word do not), averaged over
    /// the objects.
    pub consensus: f64,
}

/// Runs every generation of condition `condition` of the points from `first` on
/// (`setups[first]` is generation 0 of its scenario, the next ones its later generations),
/// repetitions `reps` in one world per generation. Results per point.
pub(super) fn run_generations(
    setups: &[Arc<Setup>],
    first: usize,
    condition: usize,
    reps: Range<u32>,
    tick: &(dyn Fn(u64) + Sync),
    finished: &(dyn Fn(Finished) + Sync),
) -> Vec<(usize, WorldResults)> {
    let count = setups[first].generation.map_or(1, |g| g.count) as usize;
    let mut out = Vec::with_capacity(count);
    let mut teachers: BTreeMap<(u32, u32), Arc<Teacher>> = BTreeMap::new();
    let mut founders: BTreeMap<u32, BTreeSet<WordId>> = BTreeMap::new();
    for (point, setup) in setups.iter().enumerate().skip(first).take(count) {
        debug_assert_eq!(
            setup.generation.map(|g| g.index as usize),
            Some(point - first),
            "a scenario's generations are consecutive points"
        );
        let mut batch = Batch::new(setup.clone(), condition, reps.clone());
        seat(batch.world_mut(), &teachers);
        batch.advance(u64::MAX, tick);
        let learned = learned(setup, batch.world_mut());
        let mut results = batch.finish_with_teachers();
        for robot in &mut results.robots {
            let (Some(Learned { caregiver, others }), Some(mind)) =
                (learned.get(&robot.id), &robot.teacher)
            else {
                continue;
            };
            let teacher = match teachers.get(&(robot.id.rep, *caregiver)) {
                Some(teacher) => Some(teacher),
                None => (setup.tutors.as_ref()).and_then(|t| t.of(robot.id.rep, *caregiver)),
            };
            let gestures = &setup.conditions[condition].gestures;
            robot.lineage = Some(Box::new(Lineage {
                names: mind.names().to_vec(),
                others: *others,
                teacher_words: teacher.and_then(|t| agreement(mind.names(), t.names())),
                teacher_verbs: teacher.and_then(|t| {
                    let verbs =
                        |m: &Teacher| -> Vec<_> { gestures.iter().map(|&g| m.verb(g)).collect() };
                    agreement(&verbs(mind), &verbs(t))
                }),
            }));
        }
        if point == first {
            founders = words_per_rep(&results);
        }
        results.lineage = reps
            .clone()
            .map(|rep| rep_lineage(&results, rep, founders.get(&rep)))
            .collect();
        finished(Finished {
            point,
            condition,
            reps: reps.clone(),
            batch: &results,
        });
        teachers = (results.robots.iter_mut())
            .filter_map(|r| Some(((r.id.rep, r.id.index), Arc::from(r.teacher.take()?))))
            .collect();
        out.push((point, results));
    }
    out
}

/// A robot of a finished generation: the caregiver attending it last, and the words of its
/// lexicon that are neither real names nor verbs.
struct Learned {
    caregiver: u32,
    others: u32,
}

/// Makes each caregiver (rep, i) of `world` robot i of that repetition in `teachers`; none
/// where `teachers` is empty (generation 0).
fn seat(world: &mut World, teachers: &BTreeMap<(u32, u32), Arc<Teacher>>) {
    let caregivers: Vec<(Entity, CaregiverId)> = world
        .query::<(Entity, &CaregiverId)>()
        .iter(world)
        .map(|(e, id)| (e, *id))
        .collect();
    crate::world::seat(world, &caregivers, |id| {
        teachers.get(&(id.rep, id.index)).cloned()
    });
}

/// Every robot of `world`: the caregiver attending it last, and the words of its lexicon
/// that are neither real names nor verbs.
fn learned(setup: &Setup, world: &mut World) -> BTreeMap<RobotId, Learned> {
    let caregivers: BTreeMap<Entity, u32> = world
        .query::<(Entity, &CaregiverId)>()
        .iter(world)
        .map(|(e, id)| (e, id.index))
        .collect();
    world
        .query::<(&RobotId, &CaredBy, &Lexicon)>()
        .iter(world)
        .map(|(id, cared_by, lexicon)| {
            let others = (lexicon.0.iter())
                .filter(|&w| setup.dictionary.kind(w) == WordKind::Proto)
                .count() as u32;
            let caregiver = *caregivers
                .get(&cared_by.0)
                .expect("every robot's caregiver is a caregiver of its world");
            (*id, Learned { caregiver, others })
        })
        .collect()
}

/// The share of the entries either side has on which both have the same; none where neither
/// has any.
fn agreement(a: &[Option<WordId>], b: &[Option<WordId>]) -> Option<f64> {
    let either = a.iter().zip(b).filter(|(x, y)| x.is_some() || y.is_some());
    let (n, same) = either.fold((0u32, 0u32), |(n, same), (x, y)| {
        (n + 1, same + u32::from(x == y))
    });
    (n > 0).then(|| f64::from(same) / f64::from(n))
}

/// The words each repetition's robots use for objects.
fn words_per_rep(results: &WorldResults) -> BTreeMap<u32, BTreeSet<WordId>> {
    let mut words: BTreeMap<u32, BTreeSet<WordId>> = BTreeMap::new();
    for robot in &results.robots {
        let names = robot.lineage.iter().flat_map(|l| l.names.iter().flatten());
        words.entry(robot.id.rep).or_default().extend(names);
    }
    words
}

/// Repetition `rep`'s vocabulary as a population, against generation 0's words `founders`.
fn rep_lineage(
    results: &WorldResults,
    rep: u32,
    founders: Option<&BTreeSet<WordId>>,
) -> RepLineage {
    let robots: Vec<&[Option<WordId>]> = (results.robots.iter())
        .filter(|r| r.id.rep == rep)
        .filter_map(|r| r.lineage.as_ref().map(|l| l.names.as_slice()))
        .collect();
    let objects = robots.first().map_or(0, |n| n.len());
    let in_use: BTreeSet<WordId> = robots
        .iter()
        .flat_map(|n| n.iter().flatten())
        .copied()
        .collect();
    let founders_kept = founders
        .filter(|f| !f.is_empty())
        .map(|f| f.intersection(&in_use).count() as f64 / f.len() as f64);
    let consensus = if robots.is_empty() || objects == 0 {
        0.0
    } else {
        let shared: f64 = (0..objects)
            .map(|o| {
                let mut counts: BTreeMap<WordId, u32> = BTreeMap::new();
                for names in &robots {
                    if let Some(w) = names[o] {
                        *counts.entry(w).or_default() += 1;
                    }
                }
                let top = counts.values().max().copied().unwrap_or(0);
                f64::from(top) / robots.len() as f64
            })
            .sum();
        shared / objects as f64
    };
    RepLineage {
        rep,
        founders_kept,
        consensus,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::RobotResult;

    /// A repetition's results whose robots use `names` for two objects.
    fn rep(names: &[[Option<WordId>; 2]]) -> WorldResults {
        let robots = (names.iter().enumerate())
            .map(|(index, names)| RobotResult {
                lineage: Some(Box::new(Lineage {
                    names: names.to_vec(),
                    others: 0,
                    teacher_words: None,
                    teacher_verbs: None,
                })),
                ..RobotResult::blank(RobotId {
                    rep: 0,
                    index: index as u32,
                })
            })
            .collect();
        WorldResults {
            robots,
            ..WorldResults::default()
        }
    }

    #[test]
    fn consensus_is_the_share_using_each_objects_commonest_word() {
        let results = rep(&[
            [Some(1), Some(2)],
            [Some(1), None],
            [Some(3), Some(2)],
            [Some(1), Some(4)],
        ]);
        let founders: BTreeSet<WordId> = [1, 5].into();
        let measured = rep_lineage(&results, 0, Some(&founders));
        // Object 0: word 1 by 3 of 4; object 1: word 2 by 2 of 4.
        assert_eq!(measured.consensus, (0.75 + 0.5) / 2.0);
        assert_eq!(
            measured.founders_kept,
            Some(0.5),
            "word 1 kept, word 5 lost"
        );
        let all = words_per_rep(&results);
        assert_eq!(all[&0], [1, 2, 3, 4].into());
        assert_eq!(rep_lineage(&results, 0, None).founders_kept, None);
    }

    #[test]
    fn agreement_counts_the_entries_either_side_has() {
        let (a, b) = (
            [Some(1), None, Some(2), None],
            [Some(1), Some(3), Some(4), None],
        );
        assert_eq!(agreement(&a, &b), Some(1.0 / 3.0));
        assert_eq!(agreement(&[None, None], &[None, None]), None);
        assert_eq!(agreement(&[Some(5)], &[Some(5)]), Some(1.0));
    }
}
