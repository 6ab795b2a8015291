//! `motorlex fork`: a kept checkpoint of a run, some scenario fields changed, run on into a
//! new folder.

use super::run::{self, Job};
use crate::checkpoint::{self, Origin};
use crate::error::Error;
use crate::experiment::Progress;
use crate::report::check_log;
use crate::scenario::{self, AxisValue, Presence, Scenario, sweep};
use std::path::{Path, PathBuf};

/// Sweepable fields a fork can change: the systems read them from the scenario at every step.
const CHANGEABLE: [&str; 7] = [
    "robot.h",
    "robot.epsilon",
    "robot.new_word_q",
    "robot.name_credit",
    "caregiver.h",
    "caregiver.understands_names",
    "caregiver.names_objects",
];

/// Why a field cannot change once a run has started, for the fields that cannot.
fn fixed(field: &str) -> Option<&'static str> {
    Some(match field {
        f if f.starts_with("population.") => "the population was spawned and paired at the start",
        "robot.babbles" => "each robot was born with its proto-words",
        "robot.affordance_rate" | "robot.naming_rate" => {
            "each robot's perceptrons were made with their rate"
        }
        "caregiver.gesture_prior" => "the caregivers' tables were filled with it at the start",
        f if f.starts_with("verb_model.") => "each robot's verb model was built with it",
        "reps" => "the repetitions were spawned at the start",
        "seed" => "every random stream was drawn from it at the start",
        "needs" | "objects" | "proto_words" => "every robot, object and need was spawned with them",
        "robot.body"
        | "robot.arm_tip"
        | "robot.gripper"
        | "robot.cameras"
        | "robot.antennas"
        | "robot.pixel_noise"
        | "robot.trajectory_steps"
        | "robot.physics"
        | "robot.dynamics"
        | "robot.initial_q" => "each robot's body, senses and Q-table were built with it",
        _ => return None,
    })
}

fn usage(set: &str, why: impl std::fmt::Display) -> Error {
    Error::Usage(format!("--set {set}: {why}"))
}

/// Changes `field` of `scenario` to `value` (RON), where it can change at step `at` of a run
/// whose worlds stand as `jobs` says.
fn change(
    scenario: &mut Scenario,
    set: &str,
    (field, value): (&str, &str),
    at: u64,
    ended: bool,
) -> Result<(), Error> {
    if field == "iterations" {
        let n: i64 = ron::from_str(value).map_err(|e| usage(set, e))?;
        if n < at as i64 {
            return Err(usage(
                set,
                format!("the checkpoint is at step {at}, past it"),
            ));
        }
        if ended {
            return Err(usage(set, "some worlds had ended at the checkpoint"));
        }
        scenario.iterations = n;
        return Ok(());
    }
    if let Some(name) = field.strip_suffix(".presence") {
        let names: Vec<String> = scenario.conditions.iter().map(|c| c.name.clone()).collect();
        let Some(condition) = scenario.conditions.iter_mut().find(|c| c.name == name) else {
            let names = names.join(", ");
            return Err(usage(
                set,
                format!("no condition {name}; the conditions: {names}"),
            ));
        };
        condition.presence = ron::from_str::<Vec<Presence>>(value).map_err(|e| {
            usage(
                set,
                format!("{e}; a presence schedule is a list such as [Leave(at: 71)]"),
            )
        })?;
        return Ok(());
    }
    if CHANGEABLE.contains(&field) {
        if scenario.sweep.iter().any(|a| a.field == field) {
            return Err(usage(set, "it is swept: every point has its own value"));
        }
        let value: AxisValue = ron::from_str(value).map_err(|e| usage(set, e))?;
        return sweep::set(scenario, field, &value).map_err(|e| usage(set, e));
    }
    Err(match fixed(field) {
        Some(why) => usage(set, format!("{field} cannot change after the start: {why}")),
        None => usage(
            set,
            format!(
                "not a field a fork can change; those that can: {}, iterations, CONDITION.presence",
                CHANGEABLE.join(", ")
            ),
        ),
    })
}

/// The run that goes on from the checkpoint at step `at` of the run in `dir`, with each of
/// `sets` (`FIELD=VALUE`) applied, into `out`.
pub(super) fn prepare(
    dir: &Path,
    at: u64,
    sets: &[String],
    out: PathBuf,
    threads: Option<usize>,
) -> Result<Job, Error> {
    if dir.to_str().is_none() {
        let shown = dir.display();
        return Err(Error::Usage(format!(
            "{shown}: a forked run's folder path must be UTF-8"
        )));
    }
    let folder = dir.join("checkpoint");
    let kept = checkpoint::list(&folder)?;
    let Some(found) = kept.iter().find(|f| f.step == at) else {
        let steps: Vec<String> = kept.iter().map(|f| f.step.to_string()).collect();
        return Err(Error::Usage(format!(
            "{}: no checkpoint at step {at} (kept: {}); a run keeps every one with --checkpoint-keep all",
            folder.display(),
            if steps.is_empty() {
                "none".into()
            } else {
                steps.join(", ")
            }
        )));
    };
    let mut from = checkpoint::read(&found.path)?;
    if (from.state.jobs.iter()).all(|j| matches!(j.progress, Progress::Done(_))) {
        return Err(Error::Usage(format!(
            "{}: every world had ended by step {at}, the run's last checkpoint: a fork from it \
             would change nothing; fork from an earlier one (a run keeps every one with \
             --checkpoint-keep all)",
            folder.display()
        )));
    }
    let spec = from.header.run.clone();
    if spec.ranks {
        return Err(Error::Usage(format!(
            "{}: a run of {} MPI ranks, whose checkpoints are rank 0's share only: it cannot \
             be forked yet",
            dir.display(),
            spec.shard.count()
        )));
    }
    run::points_of(&spec, &found.path, from.header.scenario_hash)?;
    let mut scenario = scenario::syntax(&spec.scenario, &spec.source)?;
    let ended = (from.state.jobs.iter()).any(|j| matches!(j.progress, Progress::Done(_)));
    for set in sets {
        let Some((field, value)) = set.split_once('=') else {
            return Err(usage(set, "write FIELD=VALUE"));
        };
        change(&mut scenario, set, (field.trim(), value.trim()), at, ended)?;
    }
    let source = ron::ser::to_string_pretty(&scenario, ron::ser::PrettyConfig::default())
        .map_err(|e| Error::Usage(format!("the changed scenario cannot be written: {e}")))?;
    // Problems lie in the changed text, not the file: named by the changes, not by place.
    let changed = |d: crate::error::Diagnostics| {
        let problems: Vec<String> = d.0.into_iter().map(|l| l.message).collect();
        Error::Usage(format!("with {}: {}", sets.join(" "), problems.join("; ")))
    };
    let mut points = scenario::plan(&spec.scenario, &source).map_err(changed)?;
    run::override_points(&mut points, spec.seed, spec.reps, spec.physics)?;
    run::fits(
        &points,
        (&spec.scenario, &source),
        (spec.shard, threads),
        true,
    )?;
    // A caregiver carries its condition's presence schedule: the changed one replaces it.
    for job in &mut from.state.jobs {
        if let Progress::Running(world) = &mut job.progress {
            let Some(point) = points.get(job.point) else {
                continue;
            };
            if job.condition >= point.setup.conditions.len() {
                continue;
            }
            for caregiver in &mut world.caregivers {
                caregiver.presence.schedule =
                    (point.setup.presence_of(job.condition, caregiver.id.index)).clone();
            }
        }
    }
    let spec = checkpoint::RunSpec {
        source,
        origin: Some(Origin {
            run: dir.to_owned(),
            step: at,
            changes: sets.to_vec(),
        }),
        ..spec
    };
    Ok(Job {
        scenario: spec.scenario.clone(),
        points,
        dir: out,
        threads,
        shard: spec.shard,
        spec: Some(spec),
        from: Some(from),
        // A fork's repetitions ran their first steps under other rules: run again from the
        // start, they would not be the fork's.
        replay: None,
    })
}

/// Copies the part of `dir`'s `runs.jsonl` written before the checkpoint `job` goes on from
/// into the new folder, so that the fork's log holds every world.
pub(super) fn copy_log(dir: &Path, job: &Job) -> Result<(), Error> {
    let (bytes, crc) =
        (job.from.as_ref()).map_or((0, 0), |f| (f.header.log_bytes, f.header.log_crc));
    let source = dir.join("runs.jsonl");
    let read =
        std::fs::read(&source).map_err(|e| Error::Usage(format!("{}: {e}", source.display())))?;
    let Some(head) = read.get(..bytes as usize) else {
        return Err(Error::Usage(format!(
            "{}: shorter than the checkpoint says: the run folder was changed",
            source.display()
        )));
    };
    check_log(&source, head, crc)?;
    let target = job.dir.join("runs.jsonl");
    std::fs::create_dir_all(&job.dir)
        .and_then(|()| std::fs::write(&target, head))
        .map_err(|source| Error::OutputFolder {
            path: job.dir.clone(),
            source,
        })
}
