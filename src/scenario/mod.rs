//! Scenario files: reading the RON schema users write ([`Scenario`]), expanding its sweep, and
//! compiling each point into a validated [`Setup`], every problem located in the file.
//!
//! A scenario's `robot.body` is either a bundled body's name ([`bodies`]) or a URDF path
//! relative to the scenario file.
//!
//! Every parameter the paper leaves open is a field of the schema with its default;
//! `scenarios/README.md` documents each one with its unit.

pub mod bodies;
mod compile;
pub mod generations;
mod groups;
pub mod locate;
mod schema;
mod setup;
pub mod sweep;
mod tutors;

pub use groups::{CaregiverGroupSetup, Groups, RobotGroupSetup, attended_by};
pub use schema::{
    Axis, AxisValue, Caregiver, CaregiverGroup, CheckpointPolicy, Condition, Generations,
    MemoryScope, Object, Pairing, Population, Presence, Robot, RobotGroup, Scenario, TableScope,
    Teachers, TestPhase, Trained, VerbModel,
};
pub use setup::{
    BodySetup, CaregiverParams, ConditionSetup, Generation, ObjectSetup, PlaceSetup, Setup, Sight,
};
pub use tutors::Tutors;

use crate::error::{Diagnostics, Located};
use std::path::Path;

/// A point of a sweep: its parameter values and its validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// (field, value) of every swept field; empty without a sweep.
    pub parameters: Vec<(String, AxisValue)>,
    /// The scenario at this point.
    pub setup: Setup,
}

/// Most bytes of an input file (a scenario, a robot description).
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// The text of input file `path`: a regular file (not a device or a pipe, which could be
/// endless) of at most [`MAX_INPUT_BYTES`].
pub fn read_text(path: &Path) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind, Read};
    // Looked at before it is opened: opening a named pipe waits for a writer.
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(Error::new(ErrorKind::InvalidInput, "not a regular file"));
    }
    if meta.len() > MAX_INPUT_BYTES {
        let mb = MAX_INPUT_BYTES >> 20;
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("larger than {mb} MB"),
        ));
    }
    let mut text = String::new();
    let file = std::fs::File::open(path)?;
    file.take(MAX_INPUT_BYTES).read_to_string(&mut text)?;
    Ok(text)
}

/// The text of scenario file `path`; a file that cannot be read is located at its start.
pub fn read(path: &Path) -> Result<String, Diagnostics> {
    read_text(path).map_err(|e| {
        Diagnostics(vec![Located {
            path: path.to_owned(),
            line: 1,
            col: 1,
            message: format!("cannot read the scenario: {e}"),
        }])
    })
}

/// Reads, parses and validates a scenario file, as written (a sweep is checked, not applied).
pub fn load(path: &Path) -> Result<Setup, Diagnostics> {
    parse(path, &read(path)?)
}

/// Parses and validates scenario text, as written; `path` is only used in messages.
pub fn parse(path: &Path, src: &str) -> Result<Setup, Diagnostics> {
    let scenario = syntax(path, src)?;
    let mut points = plan_of(path, src, &scenario)?;
    match points.pop() {
        // Without a sweep the one point is the scenario itself, already compiled.
        Some(point) if scenario.sweep.is_empty() && scenario.generations.is_none() => {
            Ok(point.setup)
        }
        _ => compile::compile(&scenario, path).map_err(|p| located(path, src, p, "")),
    }
}

/// Reads a scenario file and validates every point of its sweep (one point without a sweep).
pub fn load_plan(path: &Path) -> Result<Vec<Point>, Diagnostics> {
    plan(path, &read(path)?)
}

/// Parses scenario text and validates every point of its sweep; `path` is where the file is
/// (a body's path in it is relative to it) and what messages name.
pub fn plan(path: &Path, src: &str) -> Result<Vec<Point>, Diagnostics> {
    plan_of(path, src, &syntax(path, src)?)
}

/// Parses scenario text into the schema, unvalidated; `path` is what messages name.
pub fn syntax(path: &Path, src: &str) -> Result<Scenario, Diagnostics> {
    ron::from_str(src).map_err(|e| {
        Diagnostics(vec![Located {
            path: path.to_owned(),
            line: e.span.start.line.max(1),
            col: e.span.start.col.max(1),
            message: e.code.to_string(),
        }])
    })
}

fn plan_of(path: &Path, src: &str, scenario: &Scenario) -> Result<Vec<Point>, Diagnostics> {
    let points = sweep::expand(scenario, &scenario.sweep).map_err(|p| located(path, src, p, ""))?;
    points
        .into_iter()
        .map(|(parameters, point)| {
            let context = if parameters.is_empty() {
                String::new()
            } else {
                let values: Vec<String> = parameters
                    .iter()
                    .map(|(f, v)| format!("{f} = {v}"))
                    .collect();
                format!("at sweep point {}: ", values.join(", "))
            };
            let setup =
                compile::compile(&point, path).map_err(|p| located(path, src, p, &context))?;
            Ok(generations::expand(Point { parameters, setup }))
        })
        .collect::<Result<Vec<_>, _>>()
        .map(|points| points.into_iter().flatten().collect())
}

fn located(
    path: &Path,
    src: &str,
    problems: Vec<(Vec<locate::PathStep>, String)>,
    context: &str,
) -> Diagnostics {
    Diagnostics(
        problems
            .into_iter()
            .map(|(steps, message)| {
                let (line, col) = locate::line_col(src, locate::locate(src, &steps));
                Located {
                    path: path.to_owned(),
                    line,
                    col,
                    message: format!("{context}{message}"),
                }
            })
            .collect(),
    )
}
