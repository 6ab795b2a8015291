//! An experiment run in stretches of steps, every world side by side, so that between two
//! stretches the whole experiment's state can be taken (a checkpoint) and later run on from.
//!
//! Every world of every point and condition advances to the same step before the next
//! stretch begins; a world that has ended keeps its results. Worlds run the same steps as in
//! [`super::run_points`], so the results are the same bytes.

use super::{Batch, Finished, Links, Part, Shard, WorldResults, gather, jobs, pool};
use crate::scenario::Setup;
use crate::world::{RestoreError, WorldState, WorldView};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::sync::Arc;
use thiserror::Error;

/// Where one world stands between two stretches.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Progress {
    /// Still running: its whole state.
    Running(WorldState),
    /// Ended, test phase included: its results.
    Done(WorldResults),
}

/// One world of an experiment: which point and condition it plays, its repetitions (and
/// caregivers, where it holds some of a repetition's only), and where it stands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JobState {
    /// Index of the sweep point.
    pub point: usize,
    /// Index of the condition.
    pub condition: usize,
    /// Its repetitions.
    pub reps: Range<u32>,
    /// The caregivers of its repetition, where it holds some only (see [`Part`]).
    pub caregivers: Option<Range<u32>>,
    /// Its state or its results.
    pub progress: Progress,
}

impl JobState {
    /// What the world plays.
    pub fn part(&self) -> Part {
        Part {
            point: self.point,
            condition: self.condition,
            reps: self.reps.clone(),
            caregivers: self.caregivers.clone(),
        }
    }
}

/// An experiment between two stretches: every world, in the order the run deals them out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExperimentState {
    /// Steps every running world has run.
    pub step: u64,
    /// Every world.
    pub jobs: Vec<JobState>,
}

/// An experiment between two stretches, borrowed from its worlds: it serializes exactly as
/// the [`ExperimentState`] it would copy into.
#[derive(Serialize)]
#[allow(missing_docs)]
pub struct StateView<'a> {
    pub step: u64,
    pub jobs: Vec<JobView<'a>>,
}

/// One world of an experiment, borrowed: serializes as a [`JobState`].
#[derive(Serialize)]
#[allow(missing_docs)]
pub struct JobView<'a> {
    pub point: usize,
    pub condition: usize,
    pub reps: Range<u32>,
    pub caregivers: Option<Range<u32>>,
    pub progress: ProgressView<'a>,
}

impl<'a> JobView<'a> {
    /// The world that plays `part`, where it stands.
    pub fn new(part: &Part, progress: ProgressView<'a>) -> Self {
        Self {
            point: part.point,
            condition: part.condition,
            reps: part.reps.clone(),
            caregivers: part.caregivers.clone(),
            progress,
        }
    }
}

/// Where one world stands, borrowed: serializes as a [`Progress`].
#[derive(Serialize)]
pub enum ProgressView<'a> {
    /// Still running: its whole state.
    Running(Box<WorldView<'a>>),
    /// Ended, test phase included: its results.
    Done(&'a WorldResults),
}

impl StateView<'_> {
    /// The state copied out.
    pub fn to_state(self) -> ExperimentState {
        let jobs = (self.jobs.into_par_iter())
            .map(|job| JobState {
                point: job.point,
                condition: job.condition,
                reps: job.reps,
                caregivers: job.caregivers,
                progress: match job.progress {
                    ProgressView::Running(world) => Progress::Running(world.to_state()),
                    ProgressView::Done(results) => Progress::Done(results.clone()),
                },
            })
            .collect();
        ExperimentState {
            step: self.step,
            jobs,
        }
    }
}

/// Why an experiment run in stretches stopped.
#[derive(Debug, Error)]
pub enum StretchError<E: std::error::Error + 'static> {
    /// The worker threads cannot be started.
    #[error(transparent)]
    Pool(#[from] rayon::ThreadPoolBuildError),
    /// A world of the state names a point that the scenario does not have.
    #[error("world {job} of the state plays sweep point {point}, which the scenario does not have")]
    NoPoint {
        /// Index of the world in the state.
        job: usize,
        /// The point it names.
        point: usize,
    },
    /// A world of the state cannot be rebuilt.
    #[error("world {job} of the state cannot be rebuilt: {source}")]
    Restore {
        /// Index of the world in the state.
        job: usize,
        /// Why.
        source: RestoreError,
    },
    /// Saving a state failed.
    #[error(transparent)]
    Save(E),
}

/// A world being run, or its results.
enum Job {
    Running(Box<Batch>),
    Done(WorldResults),
}

/// How to run an experiment in stretches.
pub struct Stretches<'a, E> {
    /// Steps in a stretch, at least 1.
    pub every: u64,
    /// Hears the experiment's state after every stretch, the last one (every world ended)
    /// included.
    pub save: &'a mut dyn FnMut(&StateView) -> Result<(), E>,
}

/// Runs `shard`'s share of every condition of every point as [`super::run_points`] does, in stretches of
/// `stretches.every` steps, from the start or from `from`, handing the state after each to
/// `stretches.save`; `finished` hears of each world as it ends, in the order the worlds are
/// dealt out (worlds that had ended in `from` are not heard of again).
pub fn run_in_stretches<E: std::error::Error + 'static>(
    setups: &[Arc<Setup>],
    (shard, links): (Shard, Links),
    threads: usize,
    from: Option<&ExperimentState>,
    stretches: Stretches<E>,
    tick: &(dyn Fn(u64) + Sync),
    finished: &(dyn Fn(Finished) + Sync),
) -> Result<Vec<Vec<WorldResults>>, StretchError<E>> {
    let pool = pool(threads)?;
    let mut plan: Vec<Part>;
    let mut worlds: Vec<Job>;
    let mut step;
    match from {
        None => {
            plan = jobs(setups, shard, pool.current_num_threads() as u32);
            worlds = pool.install(|| {
                (plan.par_iter())
                    .map(|part| {
                        let batch = Batch::of(setups[part.point].clone(), part);
                        Job::Running(Box::new(match links(part) {
                            Some(link) => batch.linked(link),
                            None => batch,
                        }))
                    })
                    .collect()
            });
            step = 0;
        }
        Some(state) => {
            plan = Vec::with_capacity(state.jobs.len());
            for (job, j) in state.jobs.iter().enumerate() {
                if j.point >= setups.len() {
                    return Err(StretchError::NoPoint {
                        job,
                        point: j.point,
                    });
                }
                if j.condition >= setups[j.point].conditions.len() {
                    let source = RestoreError::NoCondition(j.condition);
                    return Err(StretchError::Restore { job, source });
                }
                plan.push(j.part());
            }
            worlds = pool
                .install(|| {
                    (state.jobs.par_iter().enumerate())
                        .map(|(job, j)| match &j.progress {
                            Progress::Done(results) => Ok(Job::Done(results.clone())),
                            Progress::Running(world) => {
                                Batch::restore(setups[j.point].clone(), j.condition, world)
                                    .map(|batch| match links(&j.part()) {
                                        Some(link) => batch.linked(link),
                                        None => batch,
                                    })
                                    .map(|batch| Job::Running(Box::new(batch)))
                                    .map_err(|source| (job, source))
                            }
                        })
                        .collect::<Result<_, _>>()
                })
                .map_err(|(job, source)| StretchError::Restore { job, source })?;
            step = state.step;
        }
    }
    let every = stretches.every.max(1);
    while worlds.iter().any(|w| matches!(w, Job::Running(_))) {
        let until = (step / every + 1) * every;
        let ended: Vec<bool> = pool.install(|| {
            (worlds.par_iter_mut())
                .map(|world| {
                    let Job::Running(batch) = world else {
                        return false;
                    };
                    batch.advance(until, tick);
                    let ended = batch.is_done();
                    if ended {
                        let done = Job::Done(WorldResults::default());
                        if let Job::Running(batch) = std::mem::replace(world, done) {
                            *world = Job::Done(batch.finish_with_teachers());
                        }
                    }
                    ended
                })
                .collect()
        });
        for (i, _) in ended.iter().enumerate().filter(|(_, ended)| **ended) {
            if let Job::Done(batch) = &worlds[i] {
                let part = &plan[i];
                finished(Finished {
                    point: part.point,
                    condition: part.condition,
                    reps: part.reps.clone(),
                    batch,
                });
            }
        }
        step = until;
        let state = pool.install(|| view_of(step, &plan, &mut worlds));
        (stretches.save)(&state).map_err(StretchError::Save)?;
    }
    let batches = plan
        .into_iter()
        .zip(worlds)
        .map(|(part, world)| match world {
            Job::Done(results) => (part.point, part.condition, results),
            Job::Running(_) => unreachable!("every world has ended"),
        });
    Ok(gather(setups, batches))
}

/// The experiment's state, borrowed from its worlds, taken side by side.
fn view_of<'a>(step: u64, plan: &[Part], worlds: &'a mut [Job]) -> StateView<'a> {
    let jobs = (plan.par_iter().zip(worlds.par_iter_mut()))
        .map(|(part, world)| {
            let progress = match world {
                Job::Running(batch) => ProgressView::Running(Box::new(batch.view())),
                Job::Done(results) => ProgressView::Done(results),
            };
            JobView::new(part, progress)
        })
        .collect();
    StateView { step, jobs }
}
