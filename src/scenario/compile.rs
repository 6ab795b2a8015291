//! Validation of a parsed [`Scenario`] into the [`Setup`] that worlds are built from. Each
//! section is checked by a module of its own, which collects every problem with the path of
//! the offending value; only a scenario without problems is built.

use super::Scenario;
use super::locate::PathStep;
use super::setup::Setup;
use std::path::Path;

mod build;
mod caregiver;
mod groups;
mod robot;
mod run;
mod trained;
mod verbs;
mod world;

type Problems = Vec<(Vec<PathStep<'static>>, String)>;

fn check(
    problems: &mut Problems,
    ok: bool,
    at: Vec<PathStep<'static>>,
    message: impl FnOnce() -> String,
) {
    if !ok {
        problems.push((at, message()));
    }
}

/// Reports each of `names` that an earlier one already is, at the path `at` gives its index:
/// `what "name" is listed twice`.
fn listed_once<'a>(
    problems: &mut Problems,
    names: impl Iterator<Item = &'a str>,
    what: &str,
    at: impl Fn(usize) -> Vec<PathStep<'static>>,
) {
    let names: Vec<&str> = names.collect();
    for (i, name) in names.iter().enumerate() {
        if names[..i].contains(name) {
            problems.push((at(i), format!("{what} \"{name}\" is listed twice")));
        }
    }
}

/// Validates `s` (read from `scenario_path`), returning every problem with the path of the
/// offending value; robot caregivers (`caregiver.robot`) are read from their checkpoint.
pub(super) fn compile(s: &Scenario, scenario_path: &Path) -> Result<Setup, Problems> {
    let mut setup = build_untrained(s, scenario_path)?;
    if let Some(trained) = &s.caregiver.robot {
        let tutors = trained::load(trained, &setup, scenario_path)?;
        setup.tutors = Some(std::sync::Arc::new(tutors));
    }
    Ok(setup)
}

/// Validates `s` as [`compile`] does, leaving out its robot caregivers.
fn build_untrained(s: &Scenario, scenario_path: &Path) -> Result<Setup, Problems> {
    let mut p = Problems::new();
    run::validate(s, &mut p);
    world::validate(s, &mut p);
    let bodies = robot::validate(s, scenario_path, &mut p);
    caregiver::validate(s, &mut p);
    groups::validate(s, &mut p);
    let conditions = caregiver::conditions(s, &mut p);
    verbs::validate(s, &mut p);
    if !p.is_empty() {
        return Err(p);
    }
    Ok(build::setup(s, bodies, conditions))
}
