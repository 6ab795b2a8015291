//! Validation of a parsed [`Scenario`] into the [`Setup`] that worlds are built from. Each
//! section is checked by a module of its own, which collects every problem with the path of
//! the offending value; only a scenario without problems is built.

use super::Scenario;
use super::locate::Step;
use super::setup::Setup;
use std::path::Path;

mod build;
mod caregiver;
mod robot;
mod run;
mod verbs;
mod world;

type Problems = Vec<(Vec<Step<'static>>, String)>;

fn check(
    problems: &mut Problems,
    ok: bool,
    at: Vec<Step<'static>>,
    message: impl FnOnce() -> String,
) {
    if !ok {
        problems.push((at, message()));
    }
}

fn duplicates<'a>(names: impl Iterator<Item = &'a str>) -> Vec<(usize, &'a str)> {
    let names: Vec<&str> = names.collect();
    (0..names.len())
        .filter(|&i| names[..i].contains(&names[i]))
        .map(|i| (i, names[i]))
        .collect()
}

/// Validates `s` (read from `scenario_path`), returning every problem with the path of the
/// offending value.
pub(super) fn compile(s: &Scenario, scenario_path: &Path) -> Result<Setup, Problems> {
    let mut p = Problems::new();
    run::validate(s, &mut p);
    world::validate(s, &mut p);
    let body = robot::validate(s, scenario_path, &mut p);
    caregiver::validate(s, &mut p);
    let conditions = caregiver::conditions(s, &mut p);
    verbs::validate(s, &mut p);
    if !p.is_empty() {
        return Err(p);
    }
    Ok(build::setup(s, body, conditions))
}
