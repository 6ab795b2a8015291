//! Parameter sweeps: a grid of values for some of a scenario's fields, every combination a
//! point of its own.

use super::locate::PathStep::{self, Field, Index};
use super::{Axis, AxisValue, MemoryScope, Scenario, TableScope};
use crate::verbs::Training;

/// What values a swept field takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Whole numbers (0 to 4e9).
    Whole,
    /// Finite numbers.
    Real,
    /// `true` or `false`.
    Flag,
    /// One of these names.
    Choice(&'static [&'static str]),
}

impl Kind {
    /// Whether `value` is one this kind takes.
    fn takes(self, value: &AxisValue) -> bool {
        match (self, value) {
            (Kind::Whole, AxisValue::Number(v)) => v.fract() == 0.0 && (0.0..=4e9).contains(v),
            (Kind::Real, AxisValue::Number(v)) => v.is_finite(),
            (Kind::Flag, AxisValue::Flag(_)) => true,
            (Kind::Choice(names), AxisValue::Name(n)) => names.contains(&n.as_str()),
            _ => false,
        }
    }

    /// What this kind takes, for error messages.
    fn describe(self) -> String {
        match self {
            Kind::Whole => "a whole number".into(),
            Kind::Real => "a finite number".into(),
            Kind::Flag => "true or false".into(),
            Kind::Choice(names) => format!("one of {}", names.join(", ")),
        }
    }
}

/// Both scopes of a population's caregiver memory and of its table.
const SCOPES: &[&str] = &["Shared", "PerRobot"];

/// The training schedules a sweep can name (`Every(n)` has no name of its own).
const TRAININGS: &[&str] = &["AtEnd", "Online"];

/// The fields a sweep can vary, and the values each takes.
pub const FIELDS: [(&str, Kind); 23] = [
    ("population.robots", Kind::Whole),
    ("population.caregivers", Kind::Whole),
    ("population.robots_per_caregiver", Kind::Whole),
    ("population.capacity", Kind::Whole),
    ("population.memory", Kind::Choice(SCOPES)),
    ("population.table", Kind::Choice(SCOPES)),
    ("robot.babbles", Kind::Whole),
    ("robot.h", Kind::Real),
    ("robot.epsilon", Kind::Real),
    ("robot.new_word_q", Kind::Real),
    ("robot.affordance_rate", Kind::Real),
    ("robot.naming_rate", Kind::Real),
    ("robot.name_credit", Kind::Flag),
    ("caregiver.h", Kind::Real),
    ("caregiver.gesture_prior", Kind::Real),
    ("caregiver.understands_names", Kind::Flag),
    ("caregiver.names_objects", Kind::Flag),
    ("verb_model.hidden", Kind::Whole),
    ("verb_model.epochs", Kind::Whole),
    ("verb_model.learning_rate", Kind::Real),
    ("verb_model.clip", Kind::Real),
    ("verb_model.training", Kind::Choice(TRAININGS)),
    ("reps", Kind::Whole),
];

type Problems = Vec<(Vec<PathStep<'static>>, String)>;

/// A point of the grid: (field, value) of every axis, and the scenario with them applied.
type GridPoint = (Vec<(String, AxisValue)>, Scenario);

/// Sets `field` of `s` to `value` (a field of [`FIELDS`], a value of its kind).
/// `population.robots_per_caregiver` k sets the caregivers to robots / k, rounded up; a
/// `verb_model` field needs the scenario to have a verb model (see [`expand`]).
fn apply(s: &mut Scenario, field: &str, value: &AxisValue) {
    let (number, flag) = match *value {
        AxisValue::Number(v) => (v, false),
        AxisValue::Flag(b) => (0.0, b),
        AxisValue::Name(_) => (0.0, false),
    };
    let whole = number as u32;
    let shared = matches!(value, AxisValue::Name(n) if n == "Shared");
    match field {
        "population.robots" => s.population.robots = whole,
        "population.caregivers" => s.population.caregivers = whole,
        "population.robots_per_caregiver" => {
            s.population.caregivers = s.population.robots.div_ceil(whole.max(1));
        }
        "population.capacity" => s.population.capacity = whole,
        "population.memory" => {
            s.population.memory = if shared {
                MemoryScope::Shared
            } else {
                MemoryScope::PerRobot
            }
        }
        "population.table" => {
            s.population.table = if shared {
                TableScope::Shared
            } else {
                TableScope::PerRobot
            }
        }
        "robot.babbles" => s.robot.babbles = whole,
        "robot.h" => s.robot.h = number as f32,
        "robot.epsilon" => s.robot.epsilon = number as f32,
        "robot.new_word_q" => s.robot.new_word_q = number as f32,
        "robot.affordance_rate" => s.robot.affordance_rate = number as f32,
        "robot.naming_rate" => s.robot.naming_rate = number as f32,
        "robot.name_credit" => s.robot.name_credit = flag,
        "caregiver.h" => s.caregiver.h = number as f32,
        "caregiver.gesture_prior" => s.caregiver.gesture_prior = number as f32,
        "caregiver.understands_names" => s.caregiver.understands_names = flag,
        "caregiver.names_objects" => s.caregiver.names_objects = flag,
        "verb_model.hidden"
        | "verb_model.epochs"
        | "verb_model.learning_rate"
        | "verb_model.clip"
        | "verb_model.training" => {
            // Without a verb model there is nothing to set; expand refuses such an axis.
            let Some(m) = s.verb_model.as_mut() else {
                return;
            };
            match field {
                "verb_model.hidden" => m.hidden = whole,
                "verb_model.epochs" => m.epochs = whole,
                "verb_model.learning_rate" => m.learning_rate = number as f32,
                "verb_model.clip" => m.clip = number as f32,
                _ => {
                    m.training = match value {
                        AxisValue::Name(n) if n == "Online" => Training::Online,
                        _ => Training::AtEnd,
                    }
                }
            }
        }
        "reps" => s.reps = i64::from(whole),
        _ => unreachable!("fields are checked against FIELDS"),
    }
}

/// Sets sweepable field `field` of `s` to `value`, as a sweep would; an error says why not.
pub fn set(s: &mut Scenario, field: &str, value: &AxisValue) -> Result<(), String> {
    let Some(&(_, kind)) = FIELDS.iter().find(|(name, _)| *name == field) else {
        return Err(format!("\"{field}\" is not a field that can be set"));
    };
    if !kind.takes(value) {
        return Err(format!("{field} takes {}, not {value}", kind.describe()));
    }
    if field.starts_with("verb_model.") && s.verb_model.is_none() {
        return Err(format!("the scenario has no verb_model to set {field} of"));
    }
    apply(s, field, value);
    Ok(())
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
            Some(&(_, kind)) => {
                if axis.field.starts_with("verb_model.") && s.verb_model.is_none() {
                    problems.push((
                        at("field"),
                        format!(
                            "\"{}\" is swept, but the scenario has no verb_model",
                            axis.field
                        ),
                    ));
                }
                if axis.values.is_empty() {
                    problems.push((at("values"), "a sweep axis needs at least one value".into()));
                }
                for (k, v) in axis.values.iter().enumerate() {
                    if !kind.takes(v) {
                        let here = vec![Field("sweep"), Index(i), Field("values"), Index(k)];
                        let message = format!("{} takes {}, not {v}", axis.field, kind.describe());
                        problems.push((here, message));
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
                axis.values.iter().map(move |v| {
                    let mut scenario = scenario.clone();
                    apply(&mut scenario, &axis.field, v);
                    let mut parameters = parameters.clone();
                    parameters.push((axis.field.clone(), v.clone()));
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
            values: values.iter().map(|&v| AxisValue::Number(v)).collect(),
        }
    }

    fn number(v: &AxisValue) -> f64 {
        match v {
            AxisValue::Number(x) => *x,
            _ => panic!("{v} is not a number"),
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
        let order: Vec<(f64, f64)> = points
            .iter()
            .map(|(p, _)| (number(&p[0].1), number(&p[1].1)))
            .collect();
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
    fn scopes_and_flags_are_swept_by_name() {
        let names = |names: &[&str]| Axis {
            field: String::new(),
            values: names.iter().map(|&n| AxisValue::Name(n.into())).collect(),
        };
        let axes = [
            Axis {
                field: "population.memory".into(),
                ..names(&["Shared", "PerRobot"])
            },
            Axis {
                field: "population.table".into(),
                ..names(&["PerRobot"])
            },
            Axis {
                field: "caregiver.names_objects".into(),
                values: vec![AxisValue::Flag(false)],
            },
        ];
        let points = expand(&base(), &axes).unwrap();
        let scopes: Vec<_> = points
            .iter()
            .map(|(_, s)| {
                (
                    s.population.memory,
                    s.population.table,
                    s.caregiver.names_objects,
                )
            })
            .collect();
        assert_eq!(
            scopes,
            [
                (MemoryScope::Shared, TableScope::PerRobot, false),
                (MemoryScope::PerRobot, TableScope::PerRobot, false)
            ]
        );
        assert_eq!(
            points[1].0[0],
            (
                "population.memory".into(),
                AxisValue::Name("PerRobot".into())
            )
        );
    }

    fn verbs() -> Scenario {
        let src = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper_verbs.ron"),
        )
        .expect("bundled scenario");
        ron::from_str(&src).expect("bundled scenario parses")
    }

    #[test]
    fn the_verb_model_is_swept_where_the_scenario_has_one() {
        let axes = [
            axis("verb_model.hidden", &[16.0, 64.0]),
            axis("verb_model.learning_rate", &[0.002]),
            Axis {
                field: "verb_model.training".into(),
                values: vec![AxisValue::Name("Online".into())],
            },
        ];
        let points = expand(&verbs(), &axes).unwrap();
        let models: Vec<_> = points
            .iter()
            .map(|(_, s)| {
                let m = s.verb_model.as_ref().unwrap();
                (m.hidden, m.learning_rate, m.training, m.epochs)
            })
            .collect();
        let epochs = verbs().verb_model.unwrap().epochs;
        assert_eq!(
            models,
            [
                (16, 0.002, Training::Online, epochs),
                (64, 0.002, Training::Online, epochs)
            ]
        );
        let problems = expand(&base(), &axes).unwrap_err();
        assert_eq!(problems.len(), 3, "{problems:?}");
        assert_eq!(
            problems[0].1,
            "\"verb_model.hidden\" is swept, but the scenario has no verb_model"
        );
        let bad = Axis {
            field: "verb_model.training".into(),
            values: vec![AxisValue::Name("Every".into())],
        };
        let problems = expand(&verbs(), &[bad]).unwrap_err();
        assert_eq!(
            problems[0].1,
            "verb_model.training takes one of AtEnd, Online, not Every"
        );
    }

    #[test]
    fn bad_axes_are_all_reported() {
        let axes = [
            axis("robot.colour", &[1.0]),
            axis("reps", &[2.5]),
            axis("robot.h", &[]),
            axis("robot.h", &[1.0]),
            axis("population.memory", &[1.0]),
            Axis {
                field: "caregiver.h".into(),
                values: vec![AxisValue::Name("Shared".into()), AxisValue::Flag(true)],
            },
            Axis {
                field: "population.table".into(),
                values: vec![AxisValue::Name("Sharde".into())],
            },
        ];
        let problems = expand(&base(), &axes).unwrap_err();
        assert_eq!(problems.len(), 8, "{problems:?}");
        assert!(
            problems
                .iter()
                .any(|(_, m)| m == "population.table takes one of Shared, PerRobot, not Sharde"),
            "{problems:?}"
        );
    }
}
