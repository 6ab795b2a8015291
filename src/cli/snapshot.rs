//! `motorlex snapshot`: one repetition's world state after some steps, so that users can pin
//! their own scenario's behaviour with insta or a plain diff.

use crate::error::Error;
use crate::scenario;
use crate::systems;
use crate::world::{new_world, snapshot, spawn_rep};
use std::path::Path;
use std::sync::Arc;

/// How a snapshot is printed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Encoding {
    /// RON, as the project's own snapshot tests keep it.
    #[default]
    Ron,
    /// JSON.
    Json,
}

/// The world state of repetition `rep` of condition `condition` (default: the first) of the
/// scenario at `path` (a sweep's first point) after `at` steps, as text.
pub(super) fn print(
    path: &Path,
    at: u32,
    rep: u32,
    condition: Option<&str>,
    encoding: Encoding,
) -> Result<String, Error> {
    let points = scenario::load_plan(path)?;
    let Some(point) = points.into_iter().next() else {
        return Err(Error::Usage(format!("{}: no point to run", path.display())));
    };
    let setup = Arc::new(point.setup);
    let names: Vec<&str> = setup.conditions.iter().map(|c| c.name.as_str()).collect();
    let index = match condition {
        None => 0,
        Some(name) => names.iter().position(|n| *n == name).ok_or_else(|| {
            Error::Usage(format!(
                "--condition {name}: the scenario's conditions are {}",
                names.join(", ")
            ))
        })?,
    };
    if at > setup.iterations {
        return Err(Error::Usage(format!(
            "--at {at}: the scenario has {} iterations",
            setup.iterations
        )));
    }
    if rep >= setup.reps {
        return Err(Error::Usage(format!(
            "--rep {rep}: the scenario has repetitions 0 to {}",
            setup.reps - 1
        )));
    }
    let mut world = new_world(setup.clone(), index);
    spawn_rep(&mut world, rep);
    let mut schedule = systems::schedule();
    for _ in 0..at {
        schedule.run(&mut world);
    }
    let state = snapshot(&mut world);
    let text = match encoding {
        Encoding::Ron => ron::ser::to_string_pretty(&state, ron::ser::PrettyConfig::default())
            .map_err(|e| e.to_string()),
        Encoding::Json => serde_json::to_string_pretty(&state).map_err(|e| e.to_string()),
    };
    text.map(|t| t + "\n")
        .map_err(|e| Error::Usage(format!("the state cannot be written as {encoding:?}: {e}")))
}
