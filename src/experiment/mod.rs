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
use crate::teacher::{Knowledge, Teacher};
use crate::verbs::{Measures, Trial, measure};
use crate::world::{
    Acquired, Affordance, Attention, CaregiverId, Clock, History, Lexicon, Link, Memory, Naming,
    Repertoire, RobotId, Step, Trials, Verbs, Waits,
};
use bevy_ecs::prelude::*;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

mod batch;
mod join;
mod lineage;
#[cfg(test)]
mod linked_tests;
pub mod memory;
mod shard;
mod stretches;

pub use batch::{Batch, PARALLEL_ROBOTS};
pub use join::{JoinError, PlacedWorld, join, order, worlds_of};
pub use lineage::{Lineage, RepLineage};
pub use shard::{Part, Shard, ShardError};
pub use stretches::{
    ExperimentState, JobState, JobView, Progress, ProgressView, StateView, StretchError, Stretches,
    run_in_stretches,
};

/// Most repetitions in one world.
const MAX_BATCH: u32 = 512;

/// Sizes the compute task pool that large worlds spread their robots over (`threads`, 0 for
/// all cores). The pool lives for the process: a later call keeps the first size, which
/// changes no result.
fn init_task_pool(threads: usize) {
    bevy_tasks::ComputeTaskPool::get_or_init(|| {
        let builder = bevy_tasks::TaskPoolBuilder::new();
        let builder = if threads > 0 {
            builder.num_threads(threads)
        } else {
            builder
        };
        builder.thread_name("motorlex".into()).build()
    });
}

/// Gives each world that holds part of a repetition cut among processes that talk (see
/// [`Shard::talking`]) its [`Link`] to the others; `None` for every other world.
pub type Links<'a> = &'a (dyn Fn(&Part) -> Option<Link> + Sync);

/// No world is linked: the [`Links`] of a run in one process.
pub fn unlinked(_: &Part) -> Option<Link> {
    None
}

/// A robot's Q-table as it ended: its arms and one row per context.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QTableDump {
    /// The arms, one per column.
    pub arms: Vec<Arm>,
    /// Each context with its values, in the order the contexts were met.
    pub rows: Vec<(Context, Vec<f32>)>,
}

/// What one robot of one repetition leaves behind.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotResult {
    /// Its identity.
    pub id: RobotId,
    /// Every iteration.
    pub steps: Vec<Step>,
    /// Grounded nouns acquired.
    pub nouns: u32,
    /// Grounded verbs acquired.
    pub verbs: u32,
    /// Steps spent waiting for a busy caregiver.
    pub waits: u32,
    /// The grounded words acquired (nouns and verbs), in id order.
    pub words: Vec<crate::lexicon::WordId>,
    /// When each was acquired: (its turn, 1-based; the word), in the order acquired.
    pub acquired: Vec<(u32, crate::lexicon::WordId)>,
    /// Its final Q-table, kept for robot 0 of repetition 0 only (the one reports show).
    pub table: Option<Box<QTableDump>>,
    /// Its verb model's test, if the scenario has a verb model.
    pub verb_model: Option<Box<VerbResult>>,
    /// How it speaks against its teacher, where the scenario has generations.
    pub lineage: Option<Box<Lineage>>,
    /// What it learned, as the caregiver it would make for a later run or generation; kept
    /// where the run writes checkpoints or has generations.
    pub teacher: Option<Box<Teacher>>,
}

// Every robot's result is kept until its world is summarized, a million at `population_1m`'s
// end: what only some robots have is boxed.
const _: () = assert!(std::mem::size_of::<RobotResult>() <= 128);

#[cfg(test)]
impl RobotResult {
    /// Robot `id` with nothing recorded, for tests to fill in what they look at.
    pub(crate) fn blank(id: RobotId) -> Self {
        Self {
            id,
            steps: Vec::new(),
            nouns: 0,
            verbs: 0,
            waits: 0,
            words: Vec::new(),
            acquired: Vec::new(),
            table: None,
            verb_model: None,
            lineage: None,
            teacher: None,
        }
    }
}

/// What a robot's verb model heard and how its test phase went.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VerbResult {
    /// Labels heard, repeats included.
    pub labels: u32,
    /// Distinct demonstrations (label and trajectory) heard.
    pub demonstrations: u32,
    /// The test phase's measures.
    pub measures: Measures,
    /// Every trial of the test phase, kept for robot 0 of repetition 0 only (the figures).
    pub trials: Option<Vec<Trial>>,
}

/// What one caregiver of one repetition did.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaregiverResult {
    /// Its identity.
    pub id: CaregiverId,
    /// Requests it answered.
    pub served: u64,
    /// Most requests it answered in one step.
    pub peak: u32,
    /// Objects it handed over from memory for a heard word.
    pub from_memory: u64,
    /// Of those, the ones whose meaning in its memory failed the robot.
    pub misled: u64,
    /// Steps its world ran.
    pub steps: u32,
}

/// What a world of repetitions leaves behind.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct WorldResults {
    /// Every robot, in (rep, index) order.
    pub robots: Vec<RobotResult>,
    /// Every caregiver, in (rep, index) order.
    pub caregivers: Vec<CaregiverResult>,
    /// Every repetition's vocabulary as a population, in rep order, where the scenario has
    /// generations.
    pub lineage: Vec<RepLineage>,
}

impl WorldResults {
    fn extend(&mut self, other: WorldResults) {
        self.robots.extend(other.robots);
        self.caregivers.extend(other.caregivers);
        self.lineage.extend(other.lineage);
    }

    /// Its repetitions before `end`, taken out of it (each of its lists being in rep order).
    fn take_reps(&mut self, end: u32) -> WorldResults {
        fn front<T>(list: &mut Vec<T>, before: impl Fn(&T) -> bool) -> Vec<T> {
            let rest = list.split_off(list.partition_point(before));
            std::mem::replace(list, rest)
        }
        WorldResults {
            robots: front(&mut self.robots, |r| r.id.rep < end),
            caregivers: front(&mut self.caregivers, |c| c.id.rep < end),
            lineage: front(&mut self.lineage, |l| l.rep < end),
        }
    }

    /// The results of repetitions cut at caregivers, put back as their one world would have
    /// left them: robots and caregivers in (rep, index) order, and every caregiver of a
    /// repetition with the steps of its longest part (a world runs until all its robots end).
    fn rejoin(&mut self) {
        // Each robot is in one part alone (the join refuses a caregiver given twice).
        self.robots.sort_unstable_by_key(|r| r.id);
        self.caregivers.sort_by_key(|c| c.id);
        for rep in self.caregivers.chunk_by_mut(|a, b| a.id.rep == b.id.rep) {
            let steps = rep.iter().map(|c| c.steps).max().unwrap_or(0);
            rep.iter_mut().for_each(|c| c.steps = steps);
        }
    }
}

/// Runs repetitions `reps` of condition `condition` in one world, from the first step to the
/// end of the test phase.
pub fn run_batch(
    setup: &Arc<Setup>,
    condition: usize,
    reps: std::ops::Range<u32>,
    tick: &(dyn Fn(u64) + Sync),
) -> WorldResults {
    run_part(setup, &Part::whole(0, condition, reps), &unlinked, tick)
}

/// Runs `part` (of `setup`'s point) in one world, from the first step to the end of the test
/// phase.
fn run_part(
    setup: &Arc<Setup>,
    part: &Part,
    links: Links,
    tick: &(dyn Fn(u64) + Sync),
) -> WorldResults {
    let mut batch = Batch::of(setup.clone(), part);
    if let Some(link) = links(part) {
        batch = batch.linked(link);
    }
    batch.advance(u64::MAX, tick);
    batch.finish()
}

/// The results of every robot and caregiver in `world`, each in (rep, index) order; the
/// robots' histories are moved out of the world.
pub fn collect(setup: &Setup, world: &mut World) -> WorldResults {
    let steps = world.resource::<Clock>().0;
    let mut caregivers: Vec<CaregiverResult> = world
        .query::<(&CaregiverId, &Attention)>()
        .iter(world)
        .map(|(id, attention)| CaregiverResult {
            id: *id,
            served: attention.served,
            peak: attention.peak,
            from_memory: attention.from_memory,
            misled: attention.misled,
            steps,
        })
        .collect();
    caregivers.sort_by_key(|c| c.id);
    WorldResults {
        robots: collect_robots(setup, world),
        caregivers,
        lineage: Vec::new(),
    }
}

fn collect_robots(setup: &Setup, world: &mut World) -> Vec<RobotResult> {
    let mut results: Vec<RobotResult> = world
        .query::<(
            &RobotId,
            &mut History,
            &Waits,
            &Lexicon,
            &mut Acquired,
            &Memory,
            &Repertoire,
        )>()
        .iter_mut(world)
        .map(
            |(id, mut history, waits, lexicon, mut acquired, memory, repertoire)| {
                let count = |f: fn(WordKind) -> bool| {
                    lexicon
                        .0
                        .iter()
                        .filter(|&w| f(setup.dictionary.kind(w)))
                        .count() as u32
                };
                let table = memory.0.table();
                let first = *id == RobotId { rep: 0, index: 0 };
                RobotResult {
                    id: *id,
                    steps: std::mem::take(&mut history.0),
                    nouns: count(|k| matches!(k, WordKind::Noun(_))),
                    verbs: count(|k| matches!(k, WordKind::Verb(_))),
                    waits: waits.0,
                    words: lexicon.0.iter().collect(),
                    acquired: std::mem::take(&mut acquired.0),
                    table: first.then(|| {
                        Box::new(QTableDump {
                            arms: repertoire.0.to_vec(),
                            rows: memory
                                .0
                                .contexts()
                                .iter()
                                .enumerate()
                                .map(|(i, &c)| (c, table.row(i).to_vec()))
                                .collect(),
                        })
                    }),
                    verb_model: None,
                    lineage: None,
                    teacher: None,
                }
            },
        )
        .collect();
    // A world holds each robot id once, so an unstable sort orders them as a stable one
    // would, without a buffer of half the results beside them.
    results.sort_unstable_by_key(|r| r.id);
    let mut verbs = world.query::<(&RobotId, &Verbs, &mut Trials)>();
    for (id, learner, mut trials) in verbs.iter_mut(world) {
        let Ok(at) = results.binary_search_by_key(id, |r| r.id) else {
            continue;
        };
        let result = &mut results[at];
        let learner = &learner.0;
        let demonstrated: Vec<&[f32]> = learner
            .demonstrations()
            .iter()
            .filter_map(|d| setup.body_of(id.index).target(d.trajectory))
            .collect();
        let objects: Vec<[f64; 3]> = setup
            .objects
            .iter()
            .map(|o| o.position.as_dvec3().to_array())
            .collect();
        let joints = learner.model().shape().joints;
        result.verb_model = Some(Box::new(VerbResult {
            labels: learner.labels(),
            demonstrations: learner.demonstrations().len() as u32,
            measures: measure(&trials.0, &objects, &demonstrated, joints),
            trials: (*id == RobotId { rep: 0, index: 0 }).then(|| std::mem::take(&mut trials.0)),
        }));
    }
    results
}

/// Fills in the teacher every robot of `world` makes (see [`Teacher::of`]) in `results`,
/// collected from it; the robots side by side on the current thread pool.
fn keep_teachers(setup: &Setup, world: &mut World, results: &mut WorldResults) {
    let mut robots = world.query::<(
        &RobotId,
        &Memory,
        &Repertoire,
        &Lexicon,
        &Affordance,
        &Naming,
    )>();
    let mut known: Vec<Option<Knowledge>> = (results.robots.iter()).map(|_| None).collect();
    for (id, memory, repertoire, lexicon, affordance, naming) in robots.iter(world) {
        if let Ok(at) = results.robots.binary_search_by_key(id, |r| r.id) {
            known[at] = Some(Knowledge {
                memory: &memory.0,
                arms: &repertoire.0,
                lexicon: &lexicon.0,
                affordance: &affordance.0,
                naming: &naming.0,
            });
        }
    }
    (results.robots.par_iter_mut().zip(known)).for_each(|(robot, knowledge)| {
        if let Some(knowledge) = knowledge {
            robot.teacher = Some(Box::new(Teacher::of(setup, &knowledge)));
        }
    });
}

/// Runs `reps` repetitions of every condition on `threads` threads (0: all cores); `tick` is
/// told how many robot-iterations each finished world step made. One result per condition,
/// each in (rep, index) order.
pub fn run(
    setup: &Arc<Setup>,
    reps: u32,
    threads: usize,
    tick: &(dyn Fn(u64) + Sync),
) -> Result<Vec<WorldResults>, rayon::ThreadPoolBuildError> {
    let setup = if setup.reps == reps {
        setup.clone()
    } else {
        Arc::new(Setup {
            reps,
            ..(**setup).clone()
        })
    };
    let mut points = run_points(&[setup], (Shard::WHOLE, &unlinked), threads, tick, &|_| ())?;
    Ok(points.pop().unwrap_or_default())
}

/// A world that has finished: which point of a sweep and which condition it played, its
/// repetitions, and what it left behind.
pub struct Finished<'a> {
    /// Index of the point.
    pub point: usize,
    /// Index of the condition.
    pub condition: usize,
    /// Its repetitions.
    pub reps: std::ops::Range<u32>,
    /// Its results.
    pub batch: &'a WorldResults,
}

/// Runs every condition of every point (`setup.reps` repetitions each, or `shard`'s share of
/// them) on `threads` threads (0: all cores), all worlds of all points side by side;
/// `finished` hears of each world as it ends, in no particular order. Results per point, then
/// per condition, in (rep, index) order, whatever the thread count.
pub fn run_points(
    setups: &[Arc<Setup>],
    (shard, links): (Shard, Links),
    threads: usize,
    tick: &(dyn Fn(u64) + Sync),
    finished: &(dyn Fn(Finished) + Sync),
) -> Result<Vec<Vec<WorldResults>>, rayon::ThreadPoolBuildError> {
    let pool = pool(threads)?;
    let jobs = jobs(setups, shard, pool.current_num_threads() as u32);
    let batches: Vec<(usize, usize, WorldResults)> = pool.install(|| {
        jobs.into_par_iter()
            .flat_map_iter(|part| {
                let Part {
                    point,
                    condition,
                    ref reps,
                    ..
                } = part;
                if setups[point].generation.is_some() {
                    let generations = lineage::run_generations(
                        setups,
                        point,
                        condition,
                        reps.clone(),
                        tick,
                        finished,
                    );
                    return generations
                        .into_iter()
                        .map(|(point, batch)| (point, condition, batch))
                        .collect();
                }
                let batch = run_part(&setups[point], &part, links, tick);
                finished(Finished {
                    point,
                    condition,
                    reps: reps.clone(),
                    batch: &batch,
                });
                vec![(point, condition, batch)]
            })
            .collect()
    });
    Ok(gather(setups, batches))
}

/// The pool of `threads` worker threads (0: all cores), with the compute task pool that large
/// worlds use.
fn pool(threads: usize) -> Result<rayon::ThreadPool, rayon::ThreadPoolBuildError> {
    init_task_pool(threads);
    rayon::ThreadPoolBuilder::new().num_threads(threads).build()
}

/// The worlds of `shard` of a run on `workers` threads, one per part: every condition's
/// whole repetitions cut into batches so that every worker has about two worlds; a part of
/// a repetition's caregivers is a world of its own. The later generations of a scenario run
/// in the job of their generation 0.
fn jobs(setups: &[Arc<Setup>], shard: Shard, workers: u32) -> Vec<Part> {
    (shard.parts(setups).into_iter())
        .flat_map(|part| {
            let step = match part.caregivers {
                Some(_) => 1,
                None => (part.reps.len() as u32)
                    .div_ceil(workers * 2)
                    .clamp(1, MAX_BATCH),
            };
            let end = part.reps.end;
            (part.reps.clone().step_by(step as usize)).map(move |start| Part {
                reps: start..(start + step).min(end),
                ..part.clone()
            })
        })
        .collect()
}

/// Results per point, then per condition, from each world's in the order the worlds were
/// dealt out.
fn gather(
    setups: &[Arc<Setup>],
    batches: impl IntoIterator<Item = (usize, usize, WorldResults)>,
) -> Vec<Vec<WorldResults>> {
    let mut results: Vec<Vec<WorldResults>> = setups
        .iter()
        .map(|s| vec![WorldResults::default(); s.conditions.len()])
        .collect();
    for (point, condition, batch) in batches {
        results[point][condition].extend(batch);
    }
    results
}
