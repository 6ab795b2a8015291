//! A sweep's measures against its first axis.

use super::figures;
use super::html::{escape, figure, legend};
use crate::report::summary::{ConditionSummary, PointSummary, Summary};
use std::fmt::Write as _;

/// A measure read from a condition's summary, where it has one.
pub(super) type Read = Box<dyn Fn(&ConditionSummary) -> Option<f64>>;

/// The value of a sweep point's first axis.
pub(super) fn first_value(p: &PointSummary) -> String {
    p.parameters
        .0
        .first()
        .map_or(String::new(), |(_, v)| v.to_string())
}

/// The series a condition of a sweep point belongs to: its name, and the values of the
/// other axes.
pub(super) fn series_key(p: &PointSummary, c: &ConditionSummary) -> String {
    let rest: Vec<String> = p
        .parameters
        .0
        .iter()
        .skip(1)
        .map(|(f, v)| format!("{f}={v}"))
        .collect();
    if rest.is_empty() {
        c.name.clone()
    } else {
        format!("{} [{}]", c.name, rest.join(" "))
    }
}

/// A sweep: each measure against the first swept axis, one line per condition and value of
/// the other axes.
pub(super) fn sweep_section(out: &mut String, summary: &Summary) {
    let Some(first) = summary.points.first() else {
        return;
    };
    let axis_name = first
        .parameters
        .0
        .first()
        .map_or("point", |(f, _)| f.as_str());
    let (mut axis, mut keys): (Vec<String>, Vec<String>) = (Vec::new(), Vec::new());
    for p in &summary.points {
        let value = first_value(p);
        if !axis.contains(&value) {
            axis.push(value);
        }
        for c in &p.conditions {
            let key = series_key(p, c);
            if !keys.contains(&key) {
                keys.push(key);
            }
        }
    }
    let phases = first
        .conditions
        .iter()
        .map(|c| c.convergence.len())
        .max()
        .unwrap_or(1);
    let mut measures: Vec<(String, Read)> = vec![
        (
            "grounded words per robot (mean)".to_owned(),
            Box::new(|c| Some(c.vocabulary.total.mean)),
        ),
        (
            "verbs per robot (mean)".to_owned(),
            Box::new(|c| Some(c.vocabulary.verbs.mean)),
        ),
        (
            "steps waiting per robot (mean)".to_owned(),
            Box::new(|c| Some(c.population.waits.mean)),
        ),
        (
            "objects from memory that failed the robot (share)".to_owned(),
            Box::new(|c| Some(c.population.caregiver_load.misled)),
        ),
    ];
    for k in 0..phases {
        measures.push((
            format!("phase {}: mean curve's convergence (iteration)", k + 1),
            Box::new(move |c| c.convergence.get(k).and_then(|p| p.iteration)),
        ));
        measures.push((
            format!("phase {}: robots converging (share)", k + 1),
            Box::new(move |c| c.population.convergence.get(k).map(|p| p.converged)),
        ));
    }
    let _ = writeln!(
        out,
        "<h2>Against the swept axis: {}</h2>",
        escape(axis_name)
    );
    legend(out, &keys);
    out.push_str("<div class=\"pair\">\n");
    for (m, (label, read)) in measures.iter().enumerate() {
        let series: Vec<(String, Vec<Option<f64>>)> = keys
            .iter()
            .map(|key| {
                let at = |value: &String| {
                    let points = summary.points.iter().filter(|p| first_value(p) == *value);
                    points
                        .flat_map(|p| p.conditions.iter().map(move |c| (p, c)))
                        .find(|&(p, c)| series_key(p, c) == *key)
                        .and_then(|(_, c)| read(c))
                };
                (key.clone(), axis.iter().map(at).collect())
            })
            .collect();
        if series.iter().all(|(_, v)| v.iter().all(Option::is_none)) {
            continue;
        }
        let caption = format!(
            "{} against {} (x axis: its values in the sweep's order).",
            escape(label),
            escape(axis_name)
        );
        figure(
            out,
            &format!("sweep-{m}"),
            &figures::sweep(&axis, &series, label),
            &caption,
        );
    }
    out.push_str("</div>\n");
}
