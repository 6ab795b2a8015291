//! The human summary printed by `motorlex run`.

use super::population::PopulationSummary;
use super::summary::{ConditionSummary, Dist, Summary, TestSummary};
use super::verbs::VerbModelSummary;
use std::fmt::Write as _;

fn dist(d: &Dist) -> String {
    format!("{:.2} ± {:.2}", d.mean, d.sd)
}

/// Convergence, vocabulary and the rep-0 Q-table of each condition, then the tests.
pub fn human_summary(summary: &Summary) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} — seed {}, {} reps",
        summary.scenario, summary.seed, summary.reps
    );
    let mut blocks: Vec<(String, &[ConditionSummary], &[TestSummary])> =
        vec![(String::new(), &summary.conditions, &summary.tests)];
    for point in &summary.points {
        let values: Vec<String> = point
            .parameters
            .0
            .iter()
            .map(|(f, v)| format!("{f} = {v}"))
            .collect();
        blocks.push((
            format!("\n== {}", values.join(", ")),
            &point.conditions,
            &point.tests,
        ));
    }
    for (title, conditions, tests) in blocks {
        if !title.is_empty() {
            let _ = writeln!(out, "{title}");
        }
        write_conditions(
            &mut out,
            conditions,
            summary.points.is_empty(),
            summary.reps,
        );
        write_tests(&mut out, tests);
    }
    out
}

fn write_conditions(out: &mut String, conditions: &[ConditionSummary], tables: bool, reps: u32) {
    for c in conditions {
        let _ = writeln!(
            out,
            "\n{} ({} iterations, window {})",
            c.name, c.iterations, c.window
        );
        for p in &c.convergence {
            let at = p.iteration.map_or("never".to_owned(), |i| format!("{i}"));
            let failures: Vec<String> = p
                .failures_before_first_success
                .0
                .iter()
                .map(|(n, f)| format!("{n} {f:.1}"))
                .collect();
            let _ = writeln!(
                out,
                "  phase {}..{}: converges at {at}; failures before first success: {}",
                p.phase_start,
                p.phase_end,
                failures.join(", ")
            );
        }
        let v = &c.vocabulary;
        let _ = writeln!(
            out,
            "  vocabulary: total {}, nouns {}, verbs {}",
            dist(&v.total),
            dist(&v.nouns),
            dist(&v.verbs)
        );
        if let Some(m) = &c.verb_model {
            let _ = writeln!(out, "  verb model: {}", verb_line(m));
        }
        let population = &c.population;
        // More than one robot per repetition: how they shared their caregivers.
        if population.robots > reps as usize {
            let _ = writeln!(out, "  population: {}", population_line(population));
        }
        if !tables {
            continue;
        }
        let _ = writeln!(
            out,
            "  Q-table of rep {} robot {}:",
            c.qtable.rep, c.qtable.robot
        );
        let width = c
            .qtable
            .contexts
            .iter()
            .map(|r| r.label.len())
            .max()
            .unwrap_or(0);
        if let Some(first) = c.qtable.contexts.first() {
            let _ = write!(out, "    {:width$}", "");
            for (arm, _) in &first.values.0 {
                let _ = write!(out, " {arm:>6}");
            }
            out.push('\n');
        }
        for row in &c.qtable.contexts {
            let _ = write!(out, "    {:width$}", row.label);
            for (_, q) in &row.values.0 {
                let _ = write!(out, " {q:>6.2}");
            }
            out.push('\n');
        }
    }
}

/// How the robots of a population converged, waited and loaded their caregivers.
fn population_line(p: &PopulationSummary) -> String {
    let converging: Vec<String> = p
        .convergence
        .iter()
        .map(|phase| {
            format!(
                "{:.0} % in {}..{}",
                100.0 * phase.converged,
                phase.phase_start,
                phase.phase_end
            )
        })
        .collect();
    let load = &p.caregiver_load;
    format!(
        "{} robots, converging on their own {}; waits {:.1} steps on average; caregivers answer {:.2} requests per step (peak {}), misled by a word's meaning in {:.1} % of their answers from memory",
        p.robots,
        converging.join(", "),
        p.waits.mean,
        load.requests_per_step,
        load.peak,
        100.0 * load.misled
    )
}

/// The test phase's measures, "-" where a robot had nothing to measure.
fn verb_line(m: &VerbModelSummary) -> String {
    let mm = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{:.1} mm", 1000.0 * v));
    let number = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{v:.2}"));
    let share = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{:.0} %", 100.0 * v));
    format!(
        "error {} per step on trained commands, {} at the end on novel pairs; noun-verb silhouette {}; nouns ending nearest their object {}; verb-only distance to the learned mean {} x the learned spread; {:.1} labels ({:.1} distinct) per robot",
        mm(m.trained_error_m),
        mm(m.generalisation_error_m),
        number(m.noun_verb_silhouette),
        share(m.nouns_toward_object),
        number(m.verb_mean_ratio),
        m.labels,
        m.demonstrations
    )
}

fn write_tests(out: &mut String, tests: &[TestSummary]) {
    for t in tests {
        let t_text = t.t.map_or("-".to_owned(), |t| format!("{t:.2}"));
        let _ = writeln!(
            out,
            "\n{}: {} vs {}: Welch t = {t_text}, p = {:.2e}",
            t.metric, t.a, t.b, t.p
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::population::{CaregiverLoad, Moments, PhaseSpread, Quantiles};
    use crate::report::summary::OrderedMap;

    #[test]
    fn the_population_line_gives_each_phases_share_of_converging_robots() {
        let phase = |phase_start, phase_end, converged| PhaseSpread {
            phase_start,
            phase_end,
            converged,
            iteration: None,
        };
        let p = PopulationSummary {
            robots: 1000,
            reward_quantiles: Quantiles {
                p10: Vec::new(),
                p50: Vec::new(),
                p90: Vec::new(),
            },
            vocabulary_histogram: OrderedMap(Vec::new()),
            word_share: OrderedMap(Vec::new()),
            convergence: vec![phase(1, 70, 0.974), phase(71, 300, 0.6)],
            waits: Moments {
                mean: 1.25,
                sd: 0.0,
                min: 0.0,
                max: 3.0,
            },
            caregiver_load: CaregiverLoad {
                caregivers: 200,
                requests_per_step: 5.0,
                peak: 5,
                misled: 0.144,
            },
        };
        assert_eq!(
            population_line(&p),
            "1000 robots, converging on their own 97 % in 1..70, 60 % in 71..300; waits 1.2 \
             steps on average; caregivers answer 5.00 requests per step (peak 5), misled by a \
             word's meaning in 14.4 % of their answers from memory"
        );
    }

    #[test]
    fn the_verb_line_gives_millimetres_shares_and_dashes_for_nothing_measured() {
        let m = VerbModelSummary {
            trained_error_m: Some(0.00463),
            generalisation_error_m: None,
            noun_verb_silhouette: Some(0.203),
            nouns_toward_object: Some(0.34),
            verb_mean_ratio: Some(1.0317),
            spread: Default::default(),
            labels: 19.0,
            demonstrations: 10.85,
            commands: Vec::new(),
        };
        assert_eq!(
            verb_line(&m),
            "error 4.6 mm per step on trained commands, - at the end on novel pairs; \
             noun-verb silhouette 0.20; nouns ending nearest their object 34 %; verb-only \
             distance to the learned mean 1.03 x the learned spread; 19.0 labels (10.8 \
             distinct) per robot"
        );
    }
}
