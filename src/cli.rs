//! The `motorlex` command line (see `contract.md` in the project's documentation).

use crate::error::Error;
use crate::experiment;
use crate::report::{human_summary, prepare_output, summarize, write_outputs};
use crate::scenario::{self, Setup};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// Simulates robots that learn nouns and verbs from a caregiver.
#[derive(Debug, Parser)]
#[command(name = "motorlex", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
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
        /// Output folder (default: runs/<scenario name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores); results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Parse and validate a scenario; print what it would run.
    Check {
        /// The scenario file (RON).
        scenario: PathBuf,
    },
}

fn describe(setup: &Setup) -> String {
    let mut out = format!("{}: {}\n", setup.name, setup.description.trim());
    out += &format!(
        "  {} reps x {} iterations, seed {}, window {}\n  {} robot(s) and {} caregiver(s) per rep; needs: {}; {} proto-words; objects: {}\n",
        setup.reps,
        setup.iterations,
        setup.seed,
        setup.window,
        setup.robots,
        setup.caregivers,
        setup.needs.join(", "),
        setup.proto_words.len(),
        setup
            .objects
            .iter()
            .map(|o| setup.dictionary.text(o.name))
            .collect::<Vec<_>>()
            .join(", "),
    );
    for c in &setup.conditions {
        let gestures: Vec<&str> = c.gestures.iter().map(|g| g.verb()).collect();
        let phases: Vec<String> = c
            .presence
            .phases(setup.iterations)
            .iter()
            .map(|(a, b)| format!("{a}..{b}"))
            .collect();
        out += &format!(
            "  condition {}: gestures [{}], phases {}\n",
            c.name,
            gestures.join(", "),
            phases.join(", ")
        );
    }
    let total = u64::from(setup.reps)
        * u64::from(setup.iterations)
        * u64::from(setup.robots)
        * setup.conditions.len() as u64;
    out += &format!("  {total} robot-iterations in all\n");
    out
}

/// Runs a parsed command line; returns the process exit code's error, if any.
pub fn execute(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::Check { scenario } => {
            let setup = scenario::load(&scenario)?;
            print!("{}", describe(&setup));
            Ok(())
        }
        Command::Run {
            scenario,
            reps,
            seed,
            out,
            threads,
        } => {
            if reps == Some(0) {
                return Err(Error::Usage("--reps must be at least 1".into()));
            }
            if threads == Some(0) {
                return Err(Error::Usage("--threads must be at least 1".into()));
            }
            let mut setup = scenario::load(&scenario)?;
            if let Some(seed) = seed {
                setup.seed = seed;
            }
            if let Some(reps) = reps {
                setup.reps = reps;
            }
            let dir = out.unwrap_or_else(|| PathBuf::from("runs").join(&setup.name));
            prepare_output(&dir)?;
            let setup = Arc::new(setup);
            let total = u64::from(setup.reps)
                * u64::from(setup.iterations)
                * u64::from(setup.robots)
                * setup.conditions.len() as u64;
            let bar = if std::io::stderr().is_terminal() && total >= 1_000_000 {
                let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
                if let Ok(style) = ProgressStyle::with_template(
                    "{bar:40} {percent}% {human_pos}/{human_len} robot-iterations, {eta} left",
                ) {
                    bar.set_style(style);
                }
                bar
            } else {
                ProgressBar::hidden()
            };
            let started = Instant::now();
            let results =
                experiment::run(&setup, setup.reps, threads.unwrap_or(0), &|n| bar.inc(n))
                    .map_err(|e| {
                        Error::Usage(format!(
                            "cannot start {} threads: {e}",
                            threads.unwrap_or(0)
                        ))
                    })?;
            let elapsed = started.elapsed();
            bar.finish_and_clear();
            let report = summarize(&setup, setup.reps, &results);
            write_outputs(&dir, &report)?;
            print!("{}", human_summary(&report.summary));
            println!(
                "\n{total} robot-iterations in {:.3} s ({:.1} M/s); results in {}",
                elapsed.as_secs_f64(),
                total as f64 / elapsed.as_secs_f64().max(1e-9) / 1e6,
                dir.display()
            );
            Ok(())
        }
    }
}
