//! The `motorlex` command line: its commands, flags and exit codes, as the README's "The two
//! commands" section describes them and `motorlex --help` lists them.

mod cluster;
mod describe;
mod fork;
mod play;
mod run;
mod shards;
mod snapshot;

use crate::checkpoint::{Format, Keep, RunSpec};
use crate::error::Error;
use crate::experiment::{Shard, unlinked};
use crate::kinematics::Body;
use crate::physics::Physics;
use crate::scenario::{self, bodies};
use clap::{Parser, Subcommand};
use describe::{describe, describe_body, robot_iterations};
pub use shards::MergeError;
use std::path::PathBuf;

/// Simulates robots that learn nouns and verbs from a caregiver.
#[derive(Debug, Parser)]
#[command(name = "motorlex", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub task: Task,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Task {
    /// Run every condition of a scenario and write the results.
    Run {
        /// The scenario file (RON).
        scenario: PathBuf,
        /// Repetitions per condition (default: the file's own value).
        #[arg(long)]
        reps: Option<u32>,
        /// Master seed (default: the file's own value).
        #[arg(long)]
        seed: Option<u64>,
        /// Output folder (default: runs/NAME, with the scenario's name).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores); results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// How gestures move things, overriding the file's `robot.physics`: kinematic or
        /// dynamic.
        #[arg(long)]
        physics: Option<Physics>,
        /// Write the whole experiment's state into OUT/checkpoint/ every N steps (default:
        /// the file's `checkpoint`, if it has one).
        #[arg(long, value_name = "N")]
        checkpoint_every: Option<u64>,
        /// Which checkpoints to keep: the last, or all (to fork at any of them).
        #[arg(long, value_enum)]
        checkpoint_keep: Option<Keep>,
        /// How checkpoints are written: bin (compact) or ron (to read by eye).
        #[arg(long, value_enum)]
        checkpoint_format: Option<Format>,
        /// Play shard I of N: one N-th of the repetitions of every point and condition, its
        /// results left in OUT/checkpoint/ for `motorlex merge` (I from 1 to N).
        #[arg(long, value_name = "I/N")]
        shard: Option<Shard>,
        /// Write over the files of an earlier run in the output folder.
        #[arg(long)]
        force: bool,
        /// Which repetition replay.html replays.
        #[command(flatten)]
        replay: ReplayFlags,
    },
    /// Join the folders of a run's shards (`run --shard I/N`, every I once) into the outputs
    /// the whole run would have written.
    Merge {
        /// The shards' output folders, in any order.
        #[arg(required = true, num_args = 1..)]
        dirs: Vec<PathBuf>,
        /// The whole run's output folder.
        #[arg(long)]
        out: PathBuf,
        /// Worker threads for the summaries (default: all cores); results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Write over the files of an earlier run in the output folder.
        #[arg(long)]
        force: bool,
    },
    /// Go on with a run from its last complete checkpoint; the outputs are those an
    /// uninterrupted run would have written.
    Resume {
        /// The run's output folder.
        dir: PathBuf,
        /// Worker threads (default: all cores); results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Run on from a kept checkpoint of a run, with some scenario fields changed, into a new
    /// folder.
    Fork {
        /// The run's output folder.
        dir: PathBuf,
        /// The step of the checkpoint to go on from.
        #[arg(long)]
        at: u64,
        /// A field to change, as FIELD=VALUE (the value in RON): `robot.epsilon=0.1`,
        /// `iterations=400`, `words_and_actions.presence=[]`; repeat for more.
        #[arg(long = "set", value_name = "FIELD=VALUE")]
        set: Vec<String>,
        /// The new run's output folder.
        #[arg(long)]
        out: PathBuf,
        /// Worker threads (default: all cores); results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Write over the files of an earlier run in the new folder.
        #[arg(long)]
        force: bool,
    },
    /// Print the world state of one repetition after N iterations.
    Snapshot {
        /// The scenario file (RON); a sweep's first point is taken.
        scenario: PathBuf,
        /// Steps to run first (0: as spawned); a step is an iteration of every robot that no
        /// busy caregiver keeps waiting.
        #[arg(long)]
        at: u32,
        /// The repetition.
        #[arg(long, default_value_t = 0)]
        rep: u32,
        /// The condition, by name (default: the first).
        #[arg(long)]
        condition: Option<String>,
        /// ron or json.
        #[arg(long, value_enum, default_value_t)]
        format: snapshot::Encoding,
    },
    /// Write DIR/report.html, the paper's figures and tables, from a finished run's folder.
    Report {
        /// The run's output folder.
        dir: PathBuf,
    },
    /// Parse and validate a scenario; print what it would run.
    Check {
        /// The scenario file (RON).
        scenario: PathBuf,
    },
    /// Print the kinematic chains of a robot description (URDF): joints, axes, limits, and
    /// each arm tip's zero-pose position and reach.
    Robot {
        /// The robot description: a URDF file, or a body built into motorlex (`reachy_arm`,
        /// `reachy_short_arm`).
        urdf: PathBuf,
    },
}

/// Which repetition `OUT/replay.html` replays.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
pub struct ReplayFlags {
    /// Write OUT/replay.html, the 3D replay of repetition REP (of the first point of a
    /// sweep); default: repetition 0 where a repetition has at most 4 robots.
    #[arg(long, value_name = "REP")]
    replay: Option<u32>,
    /// Write no replay.
    #[arg(long, conflicts_with = "replay")]
    no_replay: bool,
}

impl ReplayFlags {
    /// The repetition to replay in a run of `points`, if any; one the run does not have is
    /// refused.
    fn choose(self, points: &[scenario::Point]) -> Result<Option<u32>, Error> {
        let Some(first) = points.first() else {
            return Ok(None);
        };
        let reps = first.setup.reps;
        match self.replay {
            Some(rep) if rep >= reps => Err(Error::Usage(format!(
                "--replay {rep}: the run has {reps} repetition{} (0 to {})",
                if reps == 1 { "" } else { "s" },
                reps.saturating_sub(1)
            ))),
            Some(rep) => Ok(Some(rep)),
            None if self.no_replay => Ok(None),
            None => Ok(crate::replay::by_default(&first.setup).then_some(0)),
        }
    }
}

/// Writes `text` to standard output; a closed pipe (`motorlex run ... | head`) ends the
/// output quietly instead of failing.
fn show(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

/// `--threads` checked: at least 1 where given.
fn threads_of(threads: Option<usize>) -> Result<Option<usize>, Error> {
    match threads {
        Some(0) => Err(Error::Usage("--threads must be at least 1".into())),
        t => Ok(t),
    }
}

/// Runs a parsed command line; returns the process exit code's error, if any. Where `run` is
/// one of several MPI ranks, a rank refused before the ranks agreed tells them (see
/// [`cluster::Cluster::agree`]).
pub fn execute(cli: Cli) -> Result<(), Error> {
    let ranks = match cli.task {
        Task::Run { .. } | Task::Resume { .. } => cluster::Cluster::start()?,
        _ => None,
    };
    let done = dispatch(cli, ranks.as_ref());
    match (ranks, done) {
        (Some(ranks), Err(e)) if !ranks.agreed() => ranks.agree(Some(&e)),
        (_, done) => done,
    }
}

fn dispatch(cli: Cli, ranks: Option<&cluster::Cluster>) -> Result<(), Error> {
    match cli.task {
        Task::Robot { urdf } => {
            let bundled = urdf.to_str().and_then(bodies::bundled);
            let text = match bundled {
                Some(text) => text.to_owned(),
                None => scenario::read_text(&urdf).map_err(|e| {
                    Error::Usage(format!(
                        "{}: cannot read the robot description: {e}",
                        urdf.display()
                    ))
                })?,
            };
            let body = Body::from_urdf(&text)
                .map_err(|e| Error::Usage(format!("{}: {e}", urdf.display())))?;
            show(&describe_body(&body));
            Ok(())
        }
        Task::Check { scenario } => {
            let first_generation =
                |points: &[scenario::Point]| points.first().and_then(|p| p.setup.generation);
            let source = scenario::read(&scenario)?;
            let points = scenario::plan(&scenario, &source)?;
            let checkpointed = scenario::syntax(&scenario, &source)?.checkpoint.is_some();
            let estimate = run::fits(
                &points,
                (&scenario, &source),
                (Shard::WHOLE, None),
                checkpointed,
            )?;
            if let Some(first) = points.first() {
                show(&describe(&first.setup));
            }
            if points.len() > 1 {
                let what = match first_generation(&points) {
                    Some(g) => format!(
                        "{} generations, teachers {}",
                        g.count,
                        ron::to_string(&g.teachers).unwrap_or_default()
                    ),
                    None => "a sweep".to_owned(),
                };
                show(&format!("  {} points ({what}):\n", points.len()));
                for point in &points {
                    let values: Vec<String> = point
                        .parameters
                        .iter()
                        .map(|(f, v)| format!("{f} = {v}"))
                        .collect();
                    show(&format!("    {}\n", values.join(", ")));
                }
            }
            let total =
                (points.iter().map(|p| robot_iterations(&p.setup))).fold(0, u64::saturating_add);
            show(&format!("  {total} robot-iterations in all\n"));
            show(&format!(
                "  memory: about {} ({} per robot, {} robots in the worlds held at once)\n",
                describe::size(estimate.bytes),
                describe::size(estimate.per_robot),
                estimate.robots_at_once
            ));
            Ok(())
        }
        Task::Run {
            scenario,
            reps,
            seed,
            out,
            threads,
            physics,
            checkpoint_every,
            checkpoint_keep,
            checkpoint_format,
            shard,
            force,
            replay,
        } => {
            if reps.is_some_and(|r| !(1..=1_000_000).contains(&r)) {
                return Err(Error::Usage("--reps must be between 1 and 1000000".into()));
            }
            if checkpoint_every == Some(0) {
                return Err(Error::Usage("--checkpoint-every must be at least 1".into()));
            }
            let threads = threads_of(threads)?;
            let source = scenario::read(&scenario)?;
            let mut points = scenario::plan(&scenario, &source)?;
            run::override_points(&mut points, seed, reps, physics)?;
            let name = points
                .first()
                .map(|p| p.setup.name.clone())
                .unwrap_or_default();
            let dir = out.unwrap_or_else(|| PathBuf::from("runs").join(&name));
            let policy = scenario::syntax(&scenario, &source)?.checkpoint;
            let every = checkpoint_every.or(policy.map(|p| p.every));
            if every.is_some() && points.iter().any(|p| p.setup.generation.is_some()) {
                return Err(Error::Usage(format!(
                    "{}: a run with generations cannot be checkpointed yet; leave out --checkpoint-every",
                    scenario.display()
                )));
            }
            if every.is_some() && scenario.to_str().is_none() {
                return Err(Error::Usage(format!(
                    "{}: a checkpointed run's scenario path must be UTF-8",
                    scenario.display()
                )));
            }
            let shard = match shard {
                Some(shard) => (shard.fitting(&run::setups(&points)))
                    .map_err(|e| Error::Usage(e.to_string()))?,
                None => Shard::WHOLE,
            };
            if !shard.is_whole() && scenario.to_str().is_none() {
                return Err(Error::Usage(format!(
                    "{}: a shard's scenario path must be UTF-8",
                    scenario.display()
                )));
            }
            // Absolute, so that a resume from another folder finds the scenario's body.
            let absolute = std::path::absolute(&scenario).unwrap_or_else(|_| scenario.clone());
            let spec = (every.is_some() || !shard.is_whole()).then(|| RunSpec {
                scenario: absolute,
                source: source.clone(),
                seed,
                reps,
                physics,
                every,
                keep: checkpoint_keep
                    .or(policy.map(|p| p.keep))
                    .unwrap_or_default(),
                format: (checkpoint_format.or(policy.map(|p| p.format))).unwrap_or_default(),
                origin: None,
                shard,
                ranks: false,
            });
            let replay = replay.choose(&points)?;
            // An MPI rank holds the worlds of its own share.
            let held = ranks.map_or(shard, |r| r.share_of(&run::setups(&points)));
            run::fits(
                &points,
                (&scenario, &source),
                (held, threads),
                every.is_some(),
            )?;
            let job = run::Job {
                scenario,
                points,
                dir,
                threads,
                shard,
                spec,
                from: None,
                replay,
            };
            if let Some(ranks) = ranks {
                return ranks.execute(job, force);
            }
            run::claim_folder(&job.dir, force)?;
            run::execute(job, None, &unlinked)
        }
        Task::Resume { dir, threads } => {
            let threads = threads_of(threads)?;
            if let Some(ranks) = ranks {
                return ranks.resume(dir, threads);
            }
            let (job, resuming) = play::resumed(dir, threads, 0)?;
            if let Some(spec) = job.spec.as_ref().filter(|s| s.ranks) {
                return Err(Error::Usage(format!(
                    "{}: a run of {} MPI ranks; resume it with: mpirun -np {} motorlex resume {}",
                    job.dir.display(),
                    spec.shard.count(),
                    spec.shard.count(),
                    job.dir.display()
                )));
            }
            eprintln!("{resuming}");
            run::execute(job, None, &unlinked)
        }
        Task::Merge {
            dirs,
            out,
            threads,
            force,
        } => shards::merge(&dirs, &out, threads_of(threads)?, force),
        Task::Fork {
            dir,
            at,
            set,
            out,
            threads,
            force,
        } => {
            let threads = threads_of(threads)?;
            let same = |a: &std::path::Path, b: &std::path::Path| {
                std::fs::canonicalize(a)
                    .ok()
                    .is_some_and(|a| std::fs::canonicalize(b).ok() == Some(a))
            };
            if same(&dir, &out) {
                return Err(Error::Usage(format!(
                    "--out {}: a fork goes into a folder of its own, not the run it forks",
                    out.display()
                )));
            }
            let job = fork::prepare(&dir, at, &set, out, threads)?;
            run::claim_folder(&job.dir, force)?;
            fork::copy_log(&dir, &job)?;
            run::execute(job, None, &unlinked)
        }
        Task::Report { dir } => {
            let path = crate::report::report_folder(&dir)?;
            show(&format!("{}\n", path.display()));
            Ok(())
        }
        Task::Snapshot {
            scenario,
            at,
            rep,
            condition,
            format,
        } => {
            show(&snapshot::print(
                &scenario,
                at,
                rep,
                condition.as_deref(),
                format,
            )?);
            Ok(())
        }
    }
}
