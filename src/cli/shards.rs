//! Shards of a run: what `run --shard I/N` leaves (the checkpoint of its end, every world
//! ended) and says, and `motorlex merge`, which joins the shards into the outputs the whole
//! run would have written.

use super::run::{self, command_line, write_run};
use crate::checkpoint::{self, Checkpoint};
use crate::error::Error;
use crate::experiment::{
    self, JobView, Part, PlacedWorld, Progress, ProgressView, Shard, StateView,
};
use crate::report::{Provenance, RunLog, prepare_output, read_provenance, write_provenance};
use crate::scenario::Point;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why shards cannot be merged (exit code 2).
#[derive(Debug, Error)]
pub enum MergeError {
    /// The folder holds a whole run, not a shard of one.
    #[error("{}: a whole run, not a shard (run with --shard I/N)", dir.display())]
    NotAShard {
        /// The folder.
        dir: PathBuf,
    },
    /// The folder holds a run of MPI ranks, whose ranks rank 0 joins itself.
    #[error(
        "{}: a whole run of {count} MPI ranks, not a shard; it ends with: mpirun -np {count} motorlex resume {}",
        dir.display(),
        dir.display()
    )]
    Ranks {
        /// The folder.
        dir: PathBuf,
        /// Its ranks.
        count: u32,
    },
    /// The shard has not ended.
    #[error(
        "{}: shard {shard} has not ended (its last checkpoint is at step {step}); go on with: motorlex resume {}",
        dir.display(),
        dir.display()
    )]
    Unfinished {
        /// The folder.
        dir: PathBuf,
        /// Its shard.
        shard: Shard,
        /// The step of its last checkpoint.
        step: u64,
    },
    /// Two shards are of different runs.
    #[error("{}: {what} than {}, so they are not shards of one run", dir.display(), first.display())]
    OtherRun {
        /// The folder that differs.
        dir: PathBuf,
        /// The first folder given.
        first: PathBuf,
        /// How they differ.
        what: String,
    },
    /// A shard is given twice.
    #[error("shard {shard} is given twice: {} and {}", a.display(), b.display())]
    Twice {
        /// The shard.
        shard: Shard,
        /// One folder.
        a: PathBuf,
        /// The other.
        b: PathBuf,
    },
    /// Shards are missing.
    #[error("{} missing", list(*count, missing))]
    Missing {
        /// Shards in the run.
        count: u32,
        /// The indexes of those not given.
        missing: Vec<u32>,
    },
    /// The shards' repetitions do not make the whole run.
    #[error("the shards do not make the whole run: {0}")]
    Join(#[from] experiment::JoinError),
}

/// "shard 3/4 is" or "shards 2/4, 3/4 are", the first ten shown.
fn list(count: u32, indexes: &[u32]) -> String {
    let shown: Vec<String> = (indexes.iter().take(10))
        .map(|i| format!("{i}/{count}"))
        .collect();
    let more = if indexes.len() > 10 { ", ..." } else { "" };
    match indexes.len() {
        1 => format!("shard {} is", shown.join("")),
        _ => format!("shards {}{more} are", shown.join(", ")),
    }
}

/// The state of a shard whose worlds have all ended, `worlds` being what it played.
pub(super) fn ended(worlds: &[PlacedWorld]) -> StateView<'_> {
    let step = (worlds.iter())
        .flat_map(|(_, r)| r.caregivers.iter().map(|c| u64::from(c.steps)))
        .max()
        .unwrap_or(0);
    let jobs = (worlds.iter())
        .map(|(part, results)| JobView::new(part, ProgressView::Done(results)))
        .collect();
    StateView { step, jobs }
}

/// What a shard run says when it ends: which repetitions it played and how to join it.
pub(super) fn played(shard: Shard, points: &[Point], played: &[Part], dir: &Path) -> String {
    let setup = points.first().map(|p| &p.setup);
    let name = setup.map_or("", |s| s.name.as_str());
    let mut out = format!("{name}: shard {shard} played\n");
    for part in played {
        let setup = &points[part.point].setup;
        let values: Vec<String> = (points[part.point].parameters.iter())
            .map(|(f, v)| format!("{f} = {v}"))
            .collect();
        let at = if values.is_empty() {
            String::new()
        } else {
            format!(" ({})", values.join(", "))
        };
        let condition = &setup.conditions[part.condition].name;
        out += &format!("  {condition}{at}: {part}\n");
    }
    out += &format!(
        "join the {} shards into the run's outputs with: motorlex merge {} ... --out DIR\n",
        shard.count(),
        dir.display()
    );
    out
}

/// A shard's folder and its end checkpoint.
struct Found {
    dir: PathBuf,
    path: PathBuf,
    checkpoint: Checkpoint,
}

/// Whether `a` and `b` are one folder (both existing).
fn same_folder(a: &Path, b: &Path) -> bool {
    let real = |p: &Path| std::fs::canonicalize(p).ok();
    real(a).is_some_and(|a| real(b) == Some(a))
}

/// Reads the end checkpoint of the shard in `dir`.
fn read_shard(dir: &Path) -> Result<Found, Error> {
    let (path, checkpoint, skipped) = checkpoint::latest(&dir.join("checkpoint"))?;
    for line in skipped {
        eprintln!("passed over {line}");
    }
    let shard = checkpoint.header.run.shard;
    if checkpoint.header.run.ranks {
        let count = shard.count();
        return Err(MergeError::Ranks {
            dir: dir.to_owned(),
            count,
        }
        .into());
    }
    if shard.is_whole() {
        return Err(MergeError::NotAShard {
            dir: dir.to_owned(),
        }
        .into());
    }
    let running =
        (checkpoint.state.jobs.iter()).any(|j| matches!(j.progress, Progress::Running(_)));
    if running {
        return Err(MergeError::Unfinished {
            dir: dir.to_owned(),
            shard,
            step: checkpoint.header.step,
        }
        .into());
    }
    Ok(Found {
        dir: dir.to_owned(),
        path,
        checkpoint,
    })
}

/// Refuses shards that are not every shard of one run, each once.
fn check(shards: &[Found]) -> Result<(), MergeError> {
    let first = &shards[0];
    let head = &first.checkpoint.header;
    let count = head.run.shard.count();
    let mut seen: Vec<Option<&Path>> = vec![None; count as usize];
    for found in shards {
        let other = &found.checkpoint.header;
        let differs = |what: String| MergeError::OtherRun {
            dir: found.dir.clone(),
            first: first.dir.clone(),
            what,
        };
        if other.motorlex != head.motorlex {
            return Err(differs(format!(
                "written by motorlex {}, not {}",
                other.motorlex, head.motorlex
            )));
        }
        if other.run.shard.count() != count {
            return Err(differs(format!(
                "shard {} of another count of shards",
                other.run.shard
            )));
        }
        if other.run.origin != head.run.origin {
            return Err(differs("forked from another run or step".into()));
        }
        if other.scenario_hash != head.scenario_hash {
            return Err(differs(
                "another scenario, seed, number of repetitions or physics".into(),
            ));
        }
        let index = other.run.shard.index();
        let slot = &mut seen[index as usize - 1];
        if let Some(earlier) = slot {
            return Err(MergeError::Twice {
                shard: other.run.shard,
                a: earlier.to_owned(),
                b: found.dir.clone(),
            });
        }
        *slot = Some(&found.dir);
    }
    let missing: Vec<u32> = (1..=count)
        .filter(|i| seen[*i as usize - 1].is_none())
        .collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing { count, missing });
    }
    Ok(())
}

/// Joins the shards in `dirs` into the outputs of their whole run in `out` (refused where it
/// holds an earlier run, unless `force`), summarized on `threads` threads.
pub(super) fn merge(
    dirs: &[PathBuf],
    out: &Path,
    threads: Option<usize>,
    force: bool,
) -> Result<(), Error> {
    let mut shards = dirs
        .iter()
        .map(|dir| read_shard(dir))
        .collect::<Result<Vec<_>, _>>()?;
    check(&shards)?;
    if let Some(shard) = shards.iter().find(|s| same_folder(&s.dir, out)) {
        return Err(Error::Usage(format!(
            "--out {}: the merged run goes into a folder of its own, not shard {}'s",
            out.display(),
            shard.checkpoint.header.run.shard
        )));
    }
    // Shard 1's run, provenance and replay stand for the run's, whatever the order given.
    shards.sort_by_key(|s| s.checkpoint.header.run.shard.index());
    let count = shards.len();
    let header = shards[0].checkpoint.header.clone();
    let spec = &header.run;
    let points = run::points_of(spec, &shards[0].path, header.scenario_hash)?;
    let setups = run::setups(&points);
    let provenance = Provenance {
        command: command_line(),
        ..match read_provenance(&shards[0].dir)? {
            Some(kept) => kept,
            None => Provenance {
                motorlex: env!("CARGO_PKG_VERSION").to_owned(),
                scenario: spec.scenario.display().to_string(),
                scenario_hash: format!("{:016x}", header.scenario_hash),
                command: Vec::new(),
                replay: None,
            },
        }
    };
    let mut worlds: Vec<PlacedWorld> = Vec::new();
    for found in shards {
        for job in found.checkpoint.state.jobs {
            let part = job.part();
            if let Progress::Done(results) = job.progress {
                worlds.push((part, results));
            }
        }
    }
    experiment::order(&setups, &mut worlds).map_err(MergeError::from)?;
    run::claim_folder(out, force)?;
    prepare_output(out)?;
    let log = RunLog::create(out)?;
    for (part, batch) in &worlds {
        log.record(&points[part.point], part.condition, batch);
    }
    log.finish()?;
    let results = experiment::join(&setups, worlds).map_err(MergeError::from)?;
    write_provenance(out, &provenance)?;
    let origin = spec.origin.clone();
    write_run(out, &points, &results, &provenance, origin, threads)?;
    super::show(&format!(
        "\nmerged {} shards; results in {}\n",
        count,
        out.display()
    ));
    Ok(())
}
