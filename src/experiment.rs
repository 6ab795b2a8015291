//! Running an experiment: every condition, every repetition, in parallel.
//!
//! Repetitions are isolated groups of entities; a batch of them shares one world so that the
//! schedule's cost per iteration is spread over many robots. Every agent's random stream comes
//! from (seed, condition, repetition, role, index), so results do not depend on the batch size
//! or the thread count.

use crate::bandit::Context;
use crate::lexicon::WordKind;
use crate::robot::Arm;
use crate::scenario::Setup;
use crate::world::{self, History, Lexicon, Memory, Repertoire, RobotId, Step};
use bevy_ecs::prelude::*;
use rayon::prelude::*;
use std::sync::Arc;

/// Most repetitions in one world.
const MAX_BATCH: u32 = 128;

/// A robot's Q-table as it ended: its arms and one row per context.
#[derive(Clone, Debug, PartialEq)]
pub struct QTableDump {
    /// The arms, one per column.
    pub arms: Vec<Arm>,
    /// Each context with its values, in the order the contexts were met.
    pub rows: Vec<(Context, Vec<f32>)>,
}

/// What one robot of one repetition leaves behind.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotResult {
    /// Its identity.
    pub id: RobotId,
    /// Every iteration.
    pub steps: Vec<Step>,
    /// Grounded nouns acquired.
    pub nouns: u32,
    /// Grounded verbs acquired.
    pub verbs: u32,
    /// Its final Q-table.
    pub table: QTableDump,
}

/// Runs repetitions `reps` of condition `condition` in one world; returns its robots' results.
pub fn run_batch(
    setup: &Arc<Setup>,
    condition: usize,
    reps: std::ops::Range<u32>,
    tick: &(dyn Fn(u64) + Sync),
) -> Vec<RobotResult> {
    let mut world = world::new_world(setup.clone(), condition);
    let mut robots = 0u64;
    for rep in reps {
        robots += world::spawn_rep(&mut world, rep).len() as u64;
    }
    let mut schedule = world::schedule();
    for _ in 0..setup.iterations {
        schedule.run(&mut world);
        tick(robots);
    }
    collect(setup, &mut world)
}

/// The results of every robot in `world`, in (rep, index) order.
pub fn collect(setup: &Setup, world: &mut World) -> Vec<RobotResult> {
    let mut results: Vec<RobotResult> = world
        .query::<(&RobotId, &History, &Lexicon, &Memory, &Repertoire)>()
        .iter(world)
        .map(|(id, history, lexicon, memory, repertoire)| {
            let count = |f: fn(WordKind) -> bool| {
                lexicon
                    .0
                    .iter()
                    .filter(|&w| f(setup.dictionary.kind(w)))
                    .count() as u32
            };
            let table = memory.0.table();
            RobotResult {
                id: *id,
                steps: history.0.clone(),
                nouns: count(|k| matches!(k, WordKind::Noun(_))),
                verbs: count(|k| matches!(k, WordKind::Verb(_))),
                table: QTableDump {
                    arms: repertoire.0.clone(),
                    rows: memory
                        .0
                        .contexts()
                        .iter()
                        .enumerate()
                        .map(|(i, &c)| (c, table.row(i).to_vec()))
                        .collect(),
                },
            }
        })
        .collect();
    results.sort_by_key(|r| r.id);
    results
}

/// Runs `reps` repetitions of every condition on `threads` threads (0: all cores); `tick` is
/// told how many robot-iterations each finished world step made. One result list per
/// condition, each in (rep, index) order.
pub fn run(
    setup: &Arc<Setup>,
    reps: u32,
    threads: usize,
    tick: &(dyn Fn(u64) + Sync),
) -> Result<Vec<Vec<RobotResult>>, rayon::ThreadPoolBuildError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let workers = pool.current_num_threads() as u32;
    let batch = reps.div_ceil(workers * 2).clamp(1, MAX_BATCH);
    let jobs: Vec<(usize, std::ops::Range<u32>)> = (0..setup.conditions.len())
        .flat_map(|c| {
            (0..reps)
                .step_by(batch as usize)
                .map(move |start| (c, start..(start + batch).min(reps)))
        })
        .collect();
    let batches: Vec<(usize, Vec<RobotResult>)> = pool.install(|| {
        jobs.into_par_iter()
            .map(|(c, range)| (c, run_batch(setup, c, range, tick)))
            .collect()
    });
    let mut per_condition = vec![Vec::new(); setup.conditions.len()];
    for (c, results) in batches {
        per_condition[c].extend(results);
    }
    Ok(per_condition)
}
