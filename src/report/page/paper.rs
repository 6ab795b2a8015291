//! The paper's values for its scenarios, beside this run's.

use super::super::summary::{ConditionSummary, Summary};

/// One row of the table "paper vs this run": what is measured, the paper's value, this run's.
pub type Row = [String; 3];

/// The best arm of each context whose label contains `with`, as `arm at Q`.
fn best_arms(condition: &ConditionSummary, with: &str) -> String {
    let best: Vec<String> = condition
        .qtable
        .contexts
        .iter()
        .filter(|c| c.label.contains(with))
        .filter_map(|c| {
            let (arm, q) = c.values.0.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
            Some(format!("{}: {arm} at {q:.2}", c.label))
        })
        .collect();
    if best.is_empty() {
        "no such context".to_owned()
    } else {
        best.join("; ")
    }
}

fn convergence(condition: &ConditionSummary, phase: usize) -> String {
    condition
        .convergence
        .get(phase)
        .and_then(|p| p.iteration)
        .map_or("never".to_owned(), |i| format!("{i:.0}"))
}

fn row(what: &str, paper: &str, run: String) -> Row {
    [what.to_owned(), paper.to_owned(), run]
}

/// The paper's values beside this run's, for the paper's own scenarios (by name); empty for
/// any other scenario.
pub fn rows(summary: &Summary) -> Vec<Row> {
    let first = summary.conditions.first();
    let by_name = |name: &str| summary.conditions.iter().find(|c| c.name == name);
    match (summary.scenario.as_str(), first) {
        ("paper_control", Some(c)) => vec![
            row("convergence (Fig. 5a)", "62", convergence(c, 0)),
            row(
                "each need's best word (Table I)",
                "an object name, Q = 4",
                best_arms(c, "present"),
            ),
        ],
        ("paper_motor", Some(c)) => vec![
            row("first convergence (Fig. 5b)", "59", convergence(c, 0)),
            row(
                "second convergence, after the caregiver leaves at 70 (Fig. 5b)",
                "173",
                convergence(c, 1),
            ),
            row(
                "best arm with the caregiver absent (Table II)",
                "take, Q = 4",
                best_arms(c, "absent"),
            ),
        ],
        ("paper_vocabulary", Some(_)) => {
            let mut rows = Vec::new();
            if let (Some(a), Some(b)) = (by_name("words_only"), by_name("words_and_actions")) {
                rows.push(row(
                    "vocabulary without / with actions (Fig. 7)",
                    "larger with actions",
                    format!(
                        "{:.2} ± {:.2} / {:.2} ± {:.2}",
                        a.vocabulary.total.mean,
                        a.vocabulary.total.sd,
                        b.vocabulary.total.mean,
                        b.vocabulary.total.sd
                    ),
                ));
                rows.push(row(
                    "verbs without actions",
                    "0",
                    format!("{:.2}", a.vocabulary.verbs.mean),
                ));
            }
            if let Some(t) = summary.tests.iter().find(|t| {
                t.metric == "vocabulary.total" && t.a == "words_only" && t.b == "words_and_actions"
            }) {
                rows.push(row(
                    "t-test of the vocabulary (Fig. 7)",
                    "p < 0.001",
                    format!("p = {:.1e}", t.p),
                ));
            }
            rows
        }
        ("paper_verbs", Some(c)) => c
            .verb_model
            .as_ref()
            .map(|v| {
                let share =
                    |x: Option<f64>| x.map_or("-".to_owned(), |x| format!("{:.0} %", 100.0 * x));
                vec![
                    row(
                        "generated against demonstrated paths (Fig. 6)",
                        "close (shown, not measured)",
                        v.trained_error_m
                            .map_or("-".to_owned(), |e| format!("{:.1} mm per step", 1000.0 * e)),
                    ),
                    row(
                        "nouns and verbs apart in the trajectory space (Fig. 8)",
                        "two clusters (shown, not measured)",
                        v.noun_verb_silhouette
                            .map_or("-".to_owned(), |s| format!("silhouette {s:.2}")),
                    ),
                    row(
                        "noun-only trajectories toward their object",
                        "yes (stated)",
                        format!("{} end nearest their object", share(v.nouns_toward_object)),
                    ),
                ]
            })
            .unwrap_or_default(),
        _ => Vec::new(),
    }
}
