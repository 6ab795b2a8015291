//! Making a run, from the start or from a checkpoint: the experiment, its log, its
//! checkpoints and its outputs.

use super::describe::size;
use super::play::{Share, header_of, in_stretches, play};
use super::{shards, show};
use crate::checkpoint::{self, Checkpoint, CheckpointError, RunSpec, Writer};
use crate::error::{Diagnostics, Error, Located};
use crate::experiment::{
    self, ExperimentState, Links, Part, PlacedWorld, Progress as Stage, Shard, WorldResults, memory,
};
use crate::physics::Physics;
use crate::report::{
    ForkedFrom, Progress, Provenance, RunLog, Unit, human_summary, prepare_output, read_provenance,
    summarize_points, timing_line, write_atomically, write_outputs, write_provenance,
};
use crate::scenario::{self, AxisValue, Point, Setup};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// A run to make.
pub(super) struct Job {
    /// The scenario file, as the provenance names it.
    pub scenario: PathBuf,
    /// Every point of the scenario, flags applied.
    pub points: Vec<Point>,
    /// The output folder.
    pub dir: PathBuf,
    /// `--threads`.
    pub threads: Option<usize>,
    /// The share of the repetitions it plays.
    pub shard: Shard,
    /// What is asked of the run, where it writes checkpoints or is a shard.
    pub spec: Option<RunSpec>,
    /// The checkpoint it goes on from, if any.
    pub from: Option<Checkpoint>,
    /// The repetition `replay.html` replays, if any; a resumed run replays what its
    /// provenance says it started to.
    pub replay: Option<u32>,
}

/// Applies the command line's `--seed`, `--reps` and `--physics` to every point; refused
/// where `--reps` asks for more repetitions than robot caregivers of an earlier run cover.
pub(super) fn override_points(
    points: &mut [Point],
    seed: Option<u64>,
    reps: Option<u32>,
    physics: Option<Physics>,
) -> Result<(), Error> {
    for point in points {
        if let Some(seed) = seed {
            point.setup.seed = seed;
        }
        if let Some(reps) = reps {
            if let Some(tutors) = point.setup.tutors.as_ref().filter(|t| reps > t.max_reps()) {
                return Err(Error::Usage(format!(
                    "--reps {reps}: the robot caregivers' run ({}) has {} repetitions, one for \
                     each repetition taught (or set caregiver.robot.rep)",
                    tutors.checkpoint.display(),
                    tutors.reps
                )));
            }
            point.setup.reps = reps;
        }
        if let Some(physics) = physics {
            point.setup.robot.physics = physics;
        }
    }
    Ok(())
}

/// The points of the run `spec` describes, compiled again; refused unless they are what the
/// checkpoint at `path` (whose header has `hash`) was taken from.
pub(super) fn points_of(spec: &RunSpec, path: &Path, hash: u64) -> Result<Vec<Point>, Error> {
    let mut points = scenario::plan(&spec.scenario, &spec.source)?;
    override_points(&mut points, spec.seed, spec.reps, spec.physics)?;
    if checkpoint::scenario_hash(&setups(&points)) != hash {
        return Err(CheckpointError::OtherScenario {
            path: path.to_owned(),
        }
        .into());
    }
    Ok(points)
}

pub(super) fn setups(points: &[Point]) -> Vec<Arc<Setup>> {
    points.iter().map(|p| Arc::new(p.setup.clone())).collect()
}

/// The memory `shard` of a run of `points` will take on `threads` threads (`all_at_once` with
/// checkpoints), refused with a located error where it is more than the machine has left.
pub(super) fn fits(
    points: &[Point],
    (path, source): (&Path, &str),
    (shard, threads): (Shard, Option<usize>),
    all_at_once: bool,
) -> Result<memory::Estimate, Error> {
    let workers = threads.unwrap_or_else(rayon::current_num_threads) as u64;
    let estimate = memory::estimate(&setups(points), shard, workers, all_at_once);
    match memory::available() {
        Some(available) if estimate.bytes > available => {
            use crate::scenario::locate::{PathStep::Field, line_col, locate};
            let at = locate(source, &[Field("population"), Field("robots")]);
            let (line, col) = line_col(source, at);
            Err(Error::Input(Diagnostics(vec![Located {
                path: path.to_owned(),
                line,
                col,
                message: format!(
                    "the run would need about {} of memory ({} per robot, {} robots in the worlds held at once), and this machine has {} available",
                    size(estimate.bytes),
                    size(estimate.per_robot),
                    estimate.robots_at_once,
                    size(available)
                ),
            }])))
        }
        _ => Ok(estimate),
    }
}

/// The files a run writes into its folder.
const RUN_FILES: [&str; 8] = [
    "summary.json",
    "runs.jsonl",
    "curves.csv",
    "report.html",
    "replay.html",
    "provenance.json",
    "checkpoint",
    RANK_FOLDERS,
];

/// The folder, in a run's folder, of the checkpoints of an MPI run's ranks but rank 0's,
/// one folder per rank (`ranks/R/checkpoint/`).
pub(super) const RANK_FOLDERS: &str = "ranks";

/// The folder of rank `rank`'s checkpoints in the run folder `dir`: rank 0's (and a run's
/// of one process) is `dir/checkpoint`.
pub(super) fn checkpoints_of(dir: &Path, rank: u32) -> PathBuf {
    match rank {
        0 => dir.join("checkpoint"),
        r => dir
            .join(RANK_FOLDERS)
            .join(r.to_string())
            .join("checkpoint"),
    }
}

/// Makes `dir` a run's folder: refused if it holds an earlier run's files, unless `force`,
/// which removes them.
pub(super) fn claim_folder(dir: &Path, force: bool) -> Result<(), Error> {
    let earlier: Vec<&str> = RUN_FILES
        .into_iter()
        .filter(|f| dir.join(f).exists())
        .collect();
    if earlier.is_empty() {
        return Ok(());
    }
    if !force {
        return Err(Error::Usage(format!(
            "{}: holds an earlier run ({}); pass --force to write over it, or --out another folder",
            dir.display(),
            earlier.join(", ")
        )));
    }
    for file in earlier {
        let path = dir.join(file);
        let removed = if path.is_dir() {
            std::fs::remove_dir_all(&path)
        } else {
            std::fs::remove_file(&path)
        };
        removed.map_err(|source| Error::OutputFolder { path, source })?;
    }
    Ok(())
}

/// Work done before `from` was taken: robot-iterations and repetitions.
pub(super) fn done_in(from: &ExperimentState) -> (u64, u64) {
    from.jobs
        .iter()
        .fold((0, 0), |(its, reps), job| match &job.progress {
            Stage::Running(world) => {
                let turns: u64 = world.robots.iter().map(|r| u64::from(r.turns.0)).sum();
                (its + turns, reps)
            }
            Stage::Done(results) => {
                let steps: u64 = results.robots.iter().map(|r| r.steps.len() as u64).sum();
                (its + steps, reps + job.reps.len() as u64)
            }
        })
}

/// The other processes of a run shared among MPI ranks, as rank 0 sees them.
pub(super) trait Peers {
    /// Every other rank's worlds, once its share has ended, and the robot-iterations they
    /// had made before the checkpoints they resumed from.
    fn gather(&self) -> Result<(Vec<PlacedWorld>, u64), Error>;
}

/// Runs `job` and writes its outputs, with the worlds of `peers` where it is rank 0 of an MPI
/// run (whose worlds that hold part of a repetition get their `links` to the other ranks); a
/// shard writes the checkpoint of its end instead, for `motorlex merge` to join.
pub(super) fn execute(job: Job, peers: Option<&dyn Peers>, links: Links) -> Result<(), Error> {
    let Job {
        scenario,
        points,
        dir,
        threads,
        shard,
        spec,
        from,
        replay,
    } = job;
    // A resumed run's log is checked before anything in its folder changes.
    let log = match &from {
        None => {
            prepare_output(&dir)?;
            RunLog::create(&dir)?
        }
        Some(from) => {
            let log = RunLog::check(&dir, from.header.log_bytes, from.header.log_crc)?;
            prepare_output(&dir)?;
            log.resume()?
        }
    };
    let setups = setups(&points);
    // Written as the run starts; a resumed run keeps the command that started it.
    let kept = match &from {
        Some(_) => read_provenance(&dir).unwrap_or_else(|e| {
            eprintln!("{e}; recording this command's provenance instead");
            None
        }),
        None => None,
    };
    let provenance = match kept {
        Some(kept) => kept,
        None => {
            let made = Provenance {
                motorlex: env!("CARGO_PKG_VERSION").to_owned(),
                scenario: scenario.display().to_string(),
                scenario_hash: format!("{:016x}", checkpoint::scenario_hash(&setups)),
                command: command_line(),
                replay,
            };
            write_provenance(&dir, &made)?;
            made
        }
    };
    let played = shard.parts_of_every_point(&setups);
    let total = robot_iterations(&setups, &played);
    let repetitions: u64 = played.iter().map(|part| part.reps.len() as u64).sum();
    let (done_before, reps_before) = from.as_ref().map_or((0, 0), |f| done_in(&f.state));
    // Shown on a terminal once the run has lasted a second, whatever its size: a single
    // robot's verb model takes longer to train than 10^6 robot-iterations take to run, so
    // where verb models train, the bar counts repetitions.
    let (unit, work) = if setups.iter().any(|s| s.verb_model.is_some()) {
        (Unit::Repetitions, repetitions)
    } else {
        (Unit::RobotIterations, total)
    };
    let mut progress = Progress::start(unit, work, std::io::stderr().is_terminal());
    progress.robot_iterations(done_before);
    progress.repetitions(reps_before, reps_before, repetitions);
    let reps_done = AtomicU64::new(reps_before);
    let started = Instant::now();
    let finished = |f: experiment::Finished| {
        log.record(&points[f.point], f.condition, f.batch);
        let batch = f.reps.len() as u64;
        let done = reps_done.fetch_add(batch, Ordering::Relaxed);
        progress.repetitions(batch, done + batch, repetitions);
    };
    let tick = |n| progress.robot_iterations(n);
    let log_at = || log.sync();
    let results = play(
        &setups,
        (shard, links),
        threads,
        Share {
            spec: spec.as_ref(),
            from: from.as_ref().map(|f| &f.state),
            checkpoints: dir.join("checkpoint"),
            log: &log_at,
        },
        &tick,
        &finished,
    )?;
    let stretched = in_stretches(spec.as_ref(), from.is_some());
    progress.finish();
    let mut done_by_others = 0;
    let results = match peers {
        Some(peers) => {
            let ranks = |e: experiment::JoinError| Error::Ranks(e.to_string());
            let mut worlds = experiment::worlds_of(shard, &setups, results);
            let (theirs, done) = peers.gather()?;
            done_by_others = done;
            worlds.extend(theirs);
            experiment::order(&setups, &mut worlds).map_err(ranks)?;
            // This rank's worlds are in the log already.
            for (part, batch) in worlds.iter().filter(|(part, _)| !played.contains(part)) {
                log.record(&points[part.point], part.condition, batch);
            }
            experiment::join(&setups, worlds).map_err(ranks)?
        }
        None => results,
    };
    // Every rank's share included, where the run was shared among ranks.
    let elapsed = started.elapsed();
    if !shard.is_whole() && peers.is_none() {
        if let (Some(spec), None) = (&spec, stretched) {
            let worlds = experiment::worlds_of(shard, &setups, results);
            let view = shards::ended(&worlds);
            let mut writer = Writer::new(dir.join("checkpoint"), spec.format, spec.keep);
            let header = header_of(&setups, spec, view.step, log.sync()?);
            writer.write(&header, &view)?;
            writer.finish()?;
        }
        log.finish()?;
        show(&shards::played(shard, &points, &played, &dir));
        show(&timing_line(
            total - done_before,
            elapsed,
            &dir.join("checkpoint"),
        ));
        return Ok(());
    }
    log.finish()?;
    let origin = spec.and_then(|spec| spec.origin);
    write_run(&dir, &points, &results, &provenance, origin, threads)?;
    // Every rank's robot-iterations, where the run was shared among ranks.
    let made = match peers {
        Some(_) => {
            let whole = robot_iterations(&setups, &Shard::WHOLE.parts_of_every_point(&setups));
            whole - done_before - done_by_others
        }
        None => total - done_before,
    };
    show(&format!("\n{}", timing_line(made, elapsed, &dir)));
    Ok(())
}

/// Robot-iterations in the parts `played` of `setups`' points and conditions.
fn robot_iterations(setups: &[Arc<Setup>], played: &[Part]) -> u64 {
    (played.iter())
        .map(|part| {
            let setup = &setups[part.point];
            (part.robots(setup)).saturating_mul(u64::from(setup.iterations))
        })
        .fold(0, u64::saturating_add)
}

/// The command line, program name first.
pub(super) fn command_line() -> Vec<String> {
    std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect()
}

/// Writes the outputs of a run of `points` that ended with `results` into `dir`, and shows
/// its human summary.
pub(super) fn write_run(
    dir: &Path,
    points: &[Point],
    results: &[Vec<WorldResults>],
    provenance: &Provenance,
    origin: Option<checkpoint::Origin>,
    threads: Option<usize>,
) -> Result<(), Error> {
    let described: Vec<(&[(String, AxisValue)], &Setup)> = points
        .iter()
        .map(|p| (p.parameters.as_slice(), &p.setup))
        .collect();
    // Summaries walk the robots in parallel too, on as many threads as the runs.
    let mut report = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|source| Error::ThreadPool {
            requested: threads,
            source,
        })?
        .install(|| summarize_points(&described, results));
    report.summary.forked_from = origin.map(|origin| ForkedFrom {
        run: origin.run.display().to_string(),
        step: origin.step,
        changes: origin.changes,
    });
    if let (Some(rep), Some(point)) = (provenance.replay, points.first()) {
        let setup = Arc::new(point.setup.clone());
        let tapes: Vec<_> = (0..setup.conditions.len())
            .map(|c| crate::replay::record(&setup, c, rep))
            .collect();
        let html = crate::replay::page(&setup, &tapes, Some(provenance));
        write_atomically(dir, "replay.html", &html)?;
    }
    write_outputs(dir, &report, provenance)?;
    show(&human_summary(&report.summary));
    Ok(())
}
