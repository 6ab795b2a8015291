//! `caregiver.robot`: robot caregivers read from an earlier run's checkpoint, refused where
//! that run's robots do not fit this scenario (another body, other needs, objects or words),
//! have not ended, or are too few for its caregivers.

use super::Problems;
use crate::checkpoint::{self, Checkpoint};
use crate::experiment::Progress;
use crate::lexicon::Dictionary;
use crate::scenario::locate::PathStep::Field;
use crate::scenario::setup::{BodySetup, Setup};
use crate::scenario::{Scenario, Trained, Tutors, sweep};
use crate::teacher::Teacher;
use crate::world::RobotId;
use std::path::{Path, PathBuf};

/// The robot caregivers `t` names, for `setup` (compiled from a scenario read from
/// `scenario_path`, a checkpoint path in it being relative to it).
pub(super) fn load(t: &Trained, setup: &Setup, scenario_path: &Path) -> Result<Tutors, Problems> {
    let at = |f| vec![Field("caregiver"), Field("robot"), Field(f)];
    let fail = |f, message: String| vec![(at(f), message)];
    let given = scenario_path
        .parent()
        .unwrap_or(Path::new(""))
        .join(&t.checkpoint);
    let (file, found) = read(&given).map_err(|e| fail("checkpoint", e))?;
    let wrong = |message: String| fail("checkpoint", format!("{}: {message}", file.display()));
    let source = source_setup(&found, t.point).map_err(wrong)?;
    let names: Vec<&str> = source.conditions.iter().map(|c| c.name.as_str()).collect();
    let condition = match &t.condition {
        Some(name) => names.iter().position(|n| n == name).ok_or_else(|| {
            let message = format!("the run has no condition \"{name}\" (it has {names:?})");
            fail("condition", message)
        })?,
        None if names.len() == 1 => 0,
        None => {
            let message = format!("the run has conditions {names:?}: name the one that teaches");
            return Err(fail("condition", message));
        }
    };
    fits(&source, setup).map_err(wrong)?;
    let (per_rep, teachers) =
        ended_teachers(&found, (t.point as usize, condition), setup).map_err(wrong)?;
    let tutors = Tutors::new(
        file.clone(),
        t.point,
        names[condition].to_owned(),
        t.rep,
        per_rep,
        teachers,
    );
    let mut problems = Problems::new();
    let caregivers = setup.population.caregivers;
    if per_rep < caregivers {
        let message = format!(
            "{}: the run has {per_rep} robot{} per repetition, too few for {caregivers} \
             caregivers",
            file.display(),
            if per_rep == 1 { "" } else { "s" }
        );
        problems.push((vec![Field("population"), Field("caregivers")], message));
    }
    match t.rep {
        Some(rep) if rep >= tutors.reps => problems.push((
            at("rep"),
            format!(
                "the run has {} repetitions (0 to {})",
                tutors.reps,
                tutors.reps - 1
            ),
        )),
        _ if setup.reps > tutors.max_reps() => problems.push((
            vec![Field("reps")],
            format!(
                "{} repetitions, but the robot caregivers' run has {}: each repetition is \
                 taught by its own (or set caregiver.robot.rep)",
                setup.reps, tutors.reps
            ),
        )),
        _ => {}
    }
    if problems.is_empty() {
        Ok(tutors)
    } else {
        Err(problems)
    }
}

/// The checkpoint at `path`, a file or a run folder (its newest whole checkpoint), with the
/// file it was read from.
fn read(path: &Path) -> Result<(PathBuf, Checkpoint), String> {
    let why = |e: checkpoint::CheckpointError| format!("cannot read the robot caregivers: {e}");
    if path.is_dir() {
        let folder = path.join("checkpoint");
        let dir = if folder.is_dir() {
            folder
        } else {
            path.to_owned()
        };
        let (file, found, _) = checkpoint::latest(&dir).map_err(why)?;
        Ok((file, found))
    } else {
        Ok((path.to_owned(), checkpoint::read(path).map_err(why)?))
    }
}

/// Sweep point `point` of the scenario the checkpoint's run compiled, its own robot
/// caregivers left out (only its body, needs, objects and words are compared).
fn source_setup(found: &Checkpoint, point: u32) -> Result<Setup, String> {
    let run = &found.header.run;
    let scenario: Scenario = ron::from_str(&run.source).map_err(|e| {
        format!(
            "its scenario {} does not parse: {e}",
            run.scenario.display()
        )
    })?;
    let mut points = sweep::expand(&scenario, &scenario.sweep).map_err(|problems| {
        let all = joined(&problems);
        format!("its scenario {}'s sweep: {all}", run.scenario.display())
    })?;
    let count = points.len();
    if point as usize >= count {
        return Err(format!(
            "the run has {count} sweep point{} (0 to {})",
            if count == 1 { "" } else { "s" },
            count - 1
        ));
    }
    let (_, scenario) = points.swap_remove(point as usize);
    super::build_untrained(&scenario, &run.scenario).map_err(|problems| {
        let all = joined(&problems);
        format!(
            "its scenario {} no longer compiles: {all}",
            run.scenario.display()
        )
    })
}

/// The messages of `problems`, without their places, one after the other.
fn joined(problems: &Problems) -> String {
    let all: Vec<&str> = problems.iter().map(|(_, m)| m.as_str()).collect();
    all.join("; ")
}

/// Why the robots of `source` cannot care for the robots of `setup`, if they cannot.
fn fits(source: &Setup, setup: &Setup) -> Result<(), String> {
    if source.needs != setup.needs {
        return Err(format!(
            "its robots have the needs {:?}, this scenario's {:?}",
            source.needs, setup.needs
        ));
    }
    // A teacher has one of the bodies of this scenario's robots, compared as compiled (a
    // copy of the same URDF is the same body).
    let compiled = |b: &BodySetup| format!("{:?}", (&b.limb, &b.eyes));
    let here = setup.bodies_in_use(0..setup.population.robots);
    let teachers = setup.population.caregivers.min(source.population.robots);
    for taught in source.bodies_in_use(0..teachers) {
        if !here.iter().any(|b| compiled(b) == compiled(taught)) {
            let names: Vec<String> = here.iter().map(|b| format!("\"{}\"", b.name)).collect();
            return Err(format!(
                "its robots have another body (\"{}\", this scenario's {})",
                taught.name,
                names.join(", ")
            ));
        }
    }
    let objects = |s: &Setup| -> Vec<(String, u8)> {
        (s.objects.iter())
            .map(|o| (s.dictionary.text(o.name).to_owned(), o.affords))
            .collect()
    };
    if objects(source) != objects(setup) {
        return Err(format!(
            "its robots learned other objects (name, need index): {:?}, this scenario's {:?}",
            objects(source),
            objects(setup)
        ));
    }
    if source.sight != setup.sight {
        return Err("its robots saw the objects with other features".into());
    }
    if source.dictionary != setup.dictionary {
        return Err(format!(
            "its robots know other words: {:?}, against this scenario's {:?}",
            words(&source.dictionary),
            words(&setup.dictionary)
        ));
    }
    Ok(())
}

/// Every word of `dictionary`, in id order.
fn words(dictionary: &Dictionary) -> Vec<&str> {
    (0..dictionary.len())
        .map(|w| dictionary.text(w as crate::lexicon::WordId))
        .collect()
}

/// The teachers of the robots of point `point`, condition `condition` of the checkpoint, in
/// (rep, index) order, with the robots per repetition; refused unless every world of them has
/// ended, every repetition has as many, and each teacher is of `setup`'s objects and words.
fn ended_teachers(
    found: &Checkpoint,
    (point, condition): (usize, usize),
    setup: &Setup,
) -> Result<(u32, Vec<Teacher>), String> {
    let mut robots: Vec<(RobotId, Option<&Teacher>)> = Vec::new();
    for job in (found.state.jobs.iter()).filter(|j| j.point == point && j.condition == condition) {
        match &job.progress {
            Progress::Done(results) => {
                robots.extend((results.robots.iter()).map(|r| (r.id, r.teacher.as_deref())));
            }
            Progress::Running(_) => {
                return Err(format!(
                    "the world of repetitions {}..{} had not ended at step {}: robot \
                     caregivers are robots that have had all their iterations (the run's last \
                     checkpoint, written as it ends)",
                    job.reps.start, job.reps.end, found.state.step
                ));
            }
        }
    }
    robots.sort_by_key(|&(id, _)| id);
    let per_rep = robots.iter().filter(|(id, _)| id.rep == 0).count();
    let complete = per_rep > 0
        && (robots.iter().enumerate())
            .all(|(i, (id, _))| (id.rep as usize, id.index as usize) == (i / per_rep, i % per_rep));
    if !complete {
        return Err("its robots are not whole repetitions of the same size".into());
    }
    let Some(teachers) = robots
        .into_iter()
        .map(|(_, t)| t)
        .collect::<Option<Vec<_>>>()
    else {
        return Err("its robots' results keep no teachers".into());
    };
    let (objects, words) = (setup.objects.len(), setup.dictionary.len());
    if !teachers.iter().all(|t| t.fits(objects, words)) {
        return Err(format!(
            "its robots' teachers are not of {objects} objects and {words} words: the file was \
             changed"
        ));
    }
    Ok((per_rep as u32, teachers.into_iter().cloned().collect()))
}
