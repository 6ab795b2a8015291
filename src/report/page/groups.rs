//! The groups' tables: each robot group of a mixed population measured on its own, and the
//! paired tests between groups.

use super::html::{escape, table};
use crate::report::summary::ConditionSummary;

/// Writes the tables where a condition of `conditions` has groups.
pub(super) fn groups_section(out: &mut String, conditions: &[ConditionSummary]) {
    let dist = |d: &crate::report::Dist| format!("{:.2} ± {:.2}", d.mean, d.sd);
    let rows: Vec<Vec<String>> = (conditions.iter())
        .flat_map(|c| c.groups.iter().map(move |g| (c, g)))
        .map(|(c, g)| {
            let phases: Vec<String> = (g.convergence.iter())
                .map(|p| p.iteration.map_or("-".to_owned(), |i| format!("{i}")))
                .collect();
            vec![
                escape(&c.name),
                escape(&g.name),
                g.robots.to_string(),
                escape(&g.caregiver_group),
                escape(&g.body),
                match g.gestures.as_slice() {
                    [] => "words only".to_owned(),
                    verbs => escape(&verbs.join(", ")),
                },
                dist(&g.vocabulary.nouns),
                dist(&g.vocabulary.verbs),
                phases.join(", "),
                format!("{:.1}", g.waits),
                (g.verb_model.as_ref())
                    .and_then(|v| v.trained_error_m)
                    .map_or("-".to_owned(), |e| format!("{:.2}", 1000.0 * e)),
            ]
        })
        .collect();
    if rows.is_empty() {
        return;
    }
    out.push_str("<h2>Groups</h2>\n<p>Each robot group measured on its own robots of every repetition; convergence of the group's mean curve in each phase of its caregivers' presence.</p>\n");
    table(
        out,
        &[
            "condition",
            "robot group",
            "robots per repetition",
            "attended by",
            "body",
            "gestures",
            "nouns",
            "verbs",
            "convergence",
            "waits",
            "trained commands' error (mm)",
        ],
        &rows,
    );
    let number = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{v:.2}"));
    let rows: Vec<Vec<String>> = (conditions.iter())
        .flat_map(|c| c.group_tests.iter().map(move |t| (c, t)))
        .map(|(c, t)| {
            let (k, unit) = t.shown_in();
            vec![
                escape(&c.name),
                escape(&t.metric),
                format!("{} vs {}", escape(&t.a), escape(&t.b)),
                t.n.to_string(),
                format!("{:.2} vs {:.2}{unit}", k * t.mean_a, k * t.mean_b),
                number(t.t),
                format!("{:.2e}", t.p),
                (t.difference_ci95).map_or("-".to_owned(), |[lo, hi]| {
                    format!(
                        "{:.2} [{:.2}, {:.2}]{unit}",
                        k * t.difference,
                        k * lo,
                        k * hi
                    )
                }),
                number(t.cohen_dz),
            ]
        })
        .collect();
    if rows.is_empty() {
        return;
    }
    out.push_str("<p>Paired t-tests between robot groups: one pair per repetition, each the mean of the group's robots in it.</p>\n");
    table(
        out,
        &[
            "condition",
            "measure",
            "groups",
            "repetitions",
            "means",
            "t",
            "p",
            "difference [95 % CI]",
            "Cohen's d_z",
        ],
        &rows,
    );
}
