//! Parameter sweeps: a grid of values for some of a scenario's fields, every combination a
//! point of its own.

use super::locate::Step::{self, Field, Index};
use super::{Axis, Scenario};

/// The fields a sweep can vary, and whether their values must be whole numbers.
pub const FIELDS: [(&str, bool); 13] = [
    ("population.robots", true),
    ("population.caregivers", true),
    ("population.robots_per_caregiver", true),
    ("population.capacity", true),
    ("robot.h", false),
    ("robot.epsilon", false),
    ("robot.reach_radius", false),
    ("robot.new_word_q", false),
    ("robot.affordance_rate", false),
    ("robot.naming_rate", false),
    ("caregiver.h", false),
    ("caregiver.gesture_prior", false),
    ("reps", true),
];

type Problems = Vec<(Vec<Step<'static>>, String)>;

/// A point of the grid: (field, value) of every axis, and the scenario with them applied.
type GridPoint = (Vec<(String, f64)>, Scenario);

/// Sets `field` of `s` to `value` (a field of [`FIELDS`], a checked value).
/// `population.robots_per_caregiver` k sets the caregivers to robots / k, rounded up.
fn apply(s: &mut Scenario, field: &str, value: f64) {
    let whole = value as u32;
    match field {
        "population.robots" => s.population.robots = whole,
        "population.caregivers" => s.population.caregivers = whole,
        "population.robots_per_caregiver" => {
            s.population.caregivers = s.population.robots.div_ceil(whole.max(1));
        }
        "population.capacity" => s.population.capacity = whole,
        "robot.h" => s.robot.h = value as f32,
        "robot.epsilon" => s.robot.epsilon = value as f32,
        "robot.reach_radius" => s.robot.reach_radius = value as f32,
        "robot.new_word_q" => s.robot.new_word_q = value as f32,
        "robot.affordance_rate" => s.robot.affordance_rate = value as f32,
        "robot.naming_rate" => s.robot.naming_rate = value as f32,
        "caregiver.h" => s.caregiver.h = value as f32,
        "caregiver.gesture_prior" => s.caregiver.gesture_prior = value as f32,
        "reps" => s.reps = i64::from(whole),
        _ => unreachable!("fields are checked against FIELDS"),
    }
}

/// Every point of the grid of `axes` (the first axis varies slowest): its parameter values
/// and the scenario with them applied. No axis: one point, the scenario itself.
pub(super) fn expand(s: &Scenario, axes: &[Axis]) -> Result<Vec<GridPoint>, Problems> {
    let mut problems = Problems::new();
    for (i, axis) in axes.iter().enumerate() {
        let at = |f| vec![Field("sweep"), Index(i), Field(f)];
        match FIELDS.iter().find(|(name, _)| *name == axis.field) {
            None => problems.push((
                at("field"),
                format!(
                    "\"{}\" cannot be swept; the fields that can: {}",
                    axis.field,
                    FIELDS.map(|(name, _)| name).join(", ")
                ),
            )),
            Some(&(_, whole)) => {
                if axis.values.is_empty() {
                    problems.push((at("values"), "a sweep axis needs at least one value".into()));
                }
                for (k, &v) in axis.values.iter().enumerate() {
                    let bad = !v.is_finite()
                        || (whole && (v.fract() != 0.0 || !(0.0..=4e9).contains(&v)));
                    if bad {
                        let here = vec![Field("sweep"), Index(i), Field("values"), Index(k)];
                        let kind = if whole {
                            "a whole number"
                        } else {
                            "a finite number"
                        };
                        problems.push((here, format!("{} takes {kind}, not {v}", axis.field)));
                    }
                }
            }
        }
        if axes[..i].iter().any(|a| a.field == axis.field) {
            problems.push((at("field"), format!("\"{}\" is swept twice", axis.field)));
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let mut points = vec![(Vec::new(), s.clone())];
    for axis in axes {
        points = points
            .into_iter()
            .flat_map(|(parameters, scenario)| {
                axis.values.iter().map(move |&v| {
                    let mut scenario = scenario.clone();
                    apply(&mut scenario, &axis.field, v);
                    let mut parameters = parameters.clone();
                    parameters.push((axis.field.clone(), v));
                    (parameters, scenario)
                })
            })
            .collect();
    }
    Ok(points)
}
