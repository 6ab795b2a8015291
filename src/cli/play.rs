//! How one process plays its share of a run: at once, or in stretches with a checkpoint
//! after each, from the start or from the last complete checkpoint it resumes.

use super::run::{Job, checkpoints_of, fits, points_of};
use crate::checkpoint::{self, CheckpointError, FORMAT_VERSION, Header, RunSpec, Writer};
use crate::error::Error;
use crate::experiment::{
    self, ExperimentState, Links, Shard, StateView, StretchError, Stretches, WorldResults,
};
use crate::scenario::Setup;
use std::path::PathBuf;
use std::sync::Arc;

/// The job that goes on from the last complete checkpoint of the run in `dir`, rank `rank`'s
/// where it was an MPI run (see [`checkpoints_of`]), with the line that says where it goes
/// on from; says which checkpoints it passed over.
pub(super) fn resumed(
    dir: PathBuf,
    threads: Option<usize>,
    rank: u32,
) -> Result<(Job, String), Error> {
    let (path, from, skipped) = checkpoint::latest(&checkpoints_of(&dir, rank))?;
    for line in skipped {
        eprintln!("passed over {line}");
    }
    let spec = from.header.run.clone();
    let points = points_of(&spec, &path, from.header.scenario_hash)?;
    // What the run started with is in its provenance; without one, a fork's replay
    // would not be the fork's (see `fork::prepare`), and a run's is the default.
    let replay = match spec.origin {
        Some(_) => None,
        None => super::ReplayFlags::default().choose(&points)?,
    };
    fits(
        &points,
        (&spec.scenario, &spec.source),
        (spec.shard, threads),
        true,
    )?;
    let resuming = format!(
        "resuming {} from step {} ({})",
        spec.scenario.display(),
        from.header.step,
        path.display()
    );
    let job = Job {
        scenario: spec.scenario.clone(),
        points,
        dir,
        threads,
        shard: spec.shard,
        spec: Some(spec),
        from: Some(from),
        replay,
    };
    Ok((job, resuming))
}

/// How a process plays its share of a run: what the run asks for checkpoints (`spec`), the
/// state it goes on from, where its checkpoints go, and its log's length and CRC at each.
pub(super) struct Share<'a> {
    /// The run's checkpointing and shard, where it has them.
    pub spec: Option<&'a RunSpec>,
    /// The state it goes on from, where it resumes.
    pub from: Option<&'a ExperimentState>,
    /// The folder of its checkpoints.
    pub checkpoints: PathBuf,
    /// Bytes and CRC of `runs.jsonl` on disk now (see [`Header::log_bytes`]).
    pub log: &'a dyn Fn() -> Result<(u64, u32), Error>,
}

/// Plays `shard` of `setups` on `threads` threads: in stretches, with a checkpoint after
/// each, where the run checkpoints or goes on from a state; at once otherwise.
pub(super) fn play(
    setups: &[Arc<Setup>],
    (shard, links): (Shard, Links),
    threads: Option<usize>,
    share: Share,
    tick: &(dyn Fn(u64) + Sync),
    finished: &(dyn Fn(experiment::Finished) + Sync),
) -> Result<Vec<Vec<WorldResults>>, Error> {
    let no_threads = |source| Error::ThreadPool {
        requested: threads,
        source,
    };
    let Some(spec) = in_stretches(share.spec, share.from.is_some()) else {
        return experiment::run_points(
            setups,
            (shard, links),
            threads.unwrap_or(0),
            tick,
            finished,
        )
        .map_err(no_threads);
    };
    let header =
        |step| -> Result<Header, Error> { Ok(header_of(setups, spec, step, (share.log)()?)) };
    let mut writer = Writer::new(share.checkpoints.clone(), spec.format, spec.keep);
    let mut save =
        |state: &StateView| -> Result<(), Error> { Ok(writer.write(&header(state.step)?, state)?) };
    let stretches = Stretches {
        every: spec.every.unwrap_or(u64::MAX),
        save: &mut save,
    };
    let results = experiment::run_in_stretches(
        setups,
        (shard, links),
        threads.unwrap_or(0),
        share.from,
        stretches,
        tick,
        finished,
    )
    .map_err(|e| match e {
        StretchError::Pool(source) => no_threads(source),
        StretchError::Save(e) => e,
        misfit => Error::from(CheckpointError::Misfit {
            dir: share.checkpoints.clone(),
            why: misfit.to_string(),
        }),
    })?;
    writer.finish()?;
    Ok(results)
}

/// The checkpointing of a run that plays in stretches (see [`play`]): one that checkpoints, or
/// that `resumes` from a checkpoint; `None` for a run played at once.
pub(super) fn in_stretches(spec: Option<&RunSpec>, resumes: bool) -> Option<&RunSpec> {
    spec.filter(|s| s.every.is_some() || resumes)
}

/// The header of a checkpoint of `spec`'s run of `setups` at `step`, `runs.jsonl` then
/// holding `log_bytes` bytes of CRC `log_crc`.
pub(super) fn header_of(
    setups: &[Arc<Setup>],
    spec: &RunSpec,
    step: u64,
    (log_bytes, log_crc): (u64, u32),
) -> Header {
    Header {
        format: FORMAT_VERSION,
        motorlex: env!("CARGO_PKG_VERSION").to_owned(),
        scenario_hash: checkpoint::scenario_hash(setups),
        run: spec.clone(),
        step,
        log_bytes,
        log_crc,
    }
}
