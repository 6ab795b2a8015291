//! Parameter sweeps: a grid of values for some of a scenario's fields, every combination a
//! point of its own.

use super::locate::Step::{self, Field, Index};
use super::{Axis, Scenario};

/// The fields a sweep can vary, and whether their values must be whole numbers.
pub const FIELDS: [(&str, bool); 12] = [
    ("population.robots", true),
    ("population.caregivers", true),
    ("population.robots_per_caregiver", true),
    ("population.capacity", true),
    ("robot.h", false),
    ("robot.epsilon", false),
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn base() -> Scenario {
        let src = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper_control.ron"),
        )
        .expect("bundled scenario");
        ron::from_str(&src).expect("bundled scenario parses")
    }

    fn axis(field: &str, values: &[f64]) -> Axis {
        Axis {
            field: field.into(),
            values: values.to_vec(),
        }
    }

    #[test]
    fn the_grid_is_every_combination_first_axis_slowest() {
        let axes = [
            axis("population.capacity", &[1.0, 2.0]),
            axis("robot.h", &[2.0, 4.0, 8.0]),
        ];
        let points = expand(&base(), &axes).unwrap();
        assert_eq!(points.len(), 6);
        let order: Vec<(f64, f64)> = points.iter().map(|(p, _)| (p[0].1, p[1].1)).collect();
        assert_eq!(
            order,
            [
                (1.0, 2.0),
                (1.0, 4.0),
                (1.0, 8.0),
                (2.0, 2.0),
                (2.0, 4.0),
                (2.0, 8.0)
            ]
        );
        let (_, last) = &points[5];
        assert_eq!((last.population.capacity, last.robot.h), (2, 8.0));
        assert_eq!(
            expand(&base(), &[]).unwrap().len(),
            1,
            "no axis: the scenario itself"
        );
    }

    #[test]
    fn robots_per_caregiver_sets_the_caregivers() {
        let mut s = base();
        s.population.robots = 20;
        let points = expand(
            &s,
            &[axis("population.robots_per_caregiver", &[1.0, 3.0, 20.0])],
        )
        .unwrap();
        let caregivers: Vec<u32> = points
            .iter()
            .map(|(_, s)| s.population.caregivers)
            .collect();
        assert_eq!(caregivers, [20, 7, 1]);
    }

    #[test]
    fn bad_axes_are_all_reported() {
        let axes = [
            axis("robot.colour", &[1.0]),
            axis("reps", &[2.5]),
            axis("robot.h", &[]),
            axis("robot.h", &[1.0]),
        ];
        let problems = expand(&base(), &axes).unwrap_err();
        assert_eq!(problems.len(), 4, "{problems:?}");
    }
}
