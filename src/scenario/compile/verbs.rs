//! Validation of the verb model and the test phase.

use super::{Problems, check};
use crate::scenario::locate::PathStep::Field;
use crate::scenario::{Scenario, VerbModel};
use crate::verbs::Training;

/// Checks `verb_model` and `test_phase`.
pub(super) fn validate(s: &Scenario, p: &mut Problems) {
    if let Some(m) = &s.verb_model {
        for (field, problem) in problems(m) {
            p.push((vec![Field("verb_model"), Field(field)], problem));
        }
    }
    if let Some(t) = &s.test_phase {
        check(p, s.verb_model.is_some(), vec![Field("test_phase")], || {
            "a test phase needs a verb_model to generate the commanded gestures".into()
        });
        let words: Vec<&str> = t.command.split_whitespace().collect();
        check(
            p,
            words.contains(&"{verb}") && words.contains(&"{object}"),
            vec![Field("test_phase"), Field("command")],
            || {
                format!(
                    "the command \"{}\" must contain {{verb}} and {{object}} as words",
                    t.command
                )
            },
        );
    }
}

/// The problems of verb model `m`, each with its field.
pub(super) fn problems(m: &VerbModel) -> Vec<(&'static str, String)> {
    let mut problems = Vec::new();
    let mut check = |ok: bool, field, problem: String| {
        if !ok {
            problems.push((field, problem));
        }
    };
    check(
        (1..=256).contains(&m.hidden),
        "hidden",
        format!("hidden must be between 1 and 256, not {}", m.hidden),
    );
    check(
        m.learning_rate > 0.0 && m.learning_rate.is_finite(),
        "learning_rate",
        format!("learning_rate must be positive, not {}", m.learning_rate),
    );
    check(
        m.clip >= 0.0 && m.clip.is_finite(),
        "clip",
        format!("clip must be 0 (none) or positive, not {}", m.clip),
    );
    check(m.epochs >= 1, "epochs", "epochs must be at least 1".into());
    check(
        m.training != Training::Every(0),
        "training",
        "training Every(n) needs n >= 1".into(),
    );
    problems
}
