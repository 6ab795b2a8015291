//! The page's sections for one condition (Fig. 5, the Q-table, a population's spread, the
//! verb model), and Fig. 7 with the tests between conditions.

use super::figures::{self, Band, Mark, VocabularyBar};
use super::html::{escape, figure, legend, table};
use crate::report::comparison::{TestSummary, TestUnit};
use crate::report::population::{CONVERGENCE_BIN, PopulationSummary};
use crate::report::summary::{ConditionSummary, Curves, QTableSummary};
use crate::report::verb_plot::{paths_figure, words_figure};
use std::fmt::Write as _;

/// The phases (iteration spans) in which the caregiver is away.
pub(super) fn absences(c: &ConditionSummary) -> Vec<(u32, u32)> {
    let schedule = &c.caregiver_presence;
    let phases = schedule.phases(c.iterations).into_iter();
    phases
        .filter(|&(start, _)| !schedule.present_at(start))
        .collect()
}

/// Fig. 5 for one condition, with the table of its convergence.
pub(super) fn reward_section(
    out: &mut String,
    id: &str,
    c: &ConditionSummary,
    curve: &[(f64, f64)],
    reps: u32,
) {
    let schedule = &c.caregiver_presence;
    let changes: Vec<Mark> = schedule
        .changes
        .iter()
        .filter(|ch| ch.at > 1 && ch.at <= c.iterations)
        .filter(|ch| schedule.present_at(ch.at - 1) != ch.present)
        .map(|ch| Mark {
            at: f64::from(ch.at),
            label: format!(
                "caregiver {} at {}",
                if ch.present { "comes back" } else { "leaves" },
                ch.at
            ),
        })
        .collect();
    let converged: Vec<Mark> = c
        .convergence
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            p.iteration.map(|at| Mark {
                at,
                label: format!("phase {} converges at {at:.0}", k + 1),
            })
        })
        .collect();
    let y_label = format!("reward, moving average over {} iterations", c.window);
    let band = Band {
        curve,
        y_label: &y_label,
    };
    let robots = c.population.robots;
    let spread = if robots <= 1 {
        "(no band: one robot in one repetition)".to_owned()
    } else if robots as u64 == u64::from(reps) {
        format!("with a band of one standard deviation across {reps} repetitions")
    } else {
        let of = if reps == 1 {
            "one repetition".to_owned()
        } else {
            format!("{reps} repetitions")
        };
        format!("with a band of one standard deviation across {robots} robots of {of}")
    };
    let svg = figures::reward(&band, &absences(c), &changes, &converged);
    let caption = format!(
        "Fig. 5 ({}): mean moving-average reward (blue line) {spread}. Grey: the caregiver is away; grey lines: the caregiver leaves or comes back; red dashed lines: where each phase's mean curve converges (first reaches 90 % of the phase's final value from its low point).",
        escape(&c.name)
    );
    figure(out, &format!("{id}reward-{}", c.name), &svg, &caption);
    let rows: Vec<Vec<String>> = c
        .convergence
        .iter()
        .enumerate()
        .map(|(k, p)| {
            vec![
                format!("{}", k + 1),
                format!("{}–{}", p.phase_start, p.phase_end),
                if c.caregiver_presence.present_at(p.phase_start) {
                    "present"
                } else {
                    "away"
                }
                .to_owned(),
                p.iteration
                    .map_or("never".to_owned(), |i| format!("{i:.0}")),
                p.failures_before_first_success
                    .0
                    .iter()
                    .map(|(need, f)| format!("{} {f:.2}", escape(need)))
                    .collect::<Vec<_>>()
                    .join(", "),
            ]
        })
        .collect();
    table(
        out,
        &[
            "phase",
            "iterations",
            "caregiver",
            "convergence (iteration)",
            "failures before the first success, per need",
        ],
        &rows,
    );
}

/// Tables I and II: the Q-table of rep 0's first robot as a heat map, each context's best
/// arm outlined.
pub(super) fn qtable_section(out: &mut String, q: &QTableSummary) {
    let Some(first) = q.contexts.first() else {
        return;
    };
    let arms: Vec<&str> = first.values.0.iter().map(|(a, _)| a.as_str()).collect();
    let extreme = q
        .contexts
        .iter()
        .flat_map(|c| c.values.0.iter().map(|(_, v)| v.abs()))
        .fold(1e-9, f64::max);
    let _ = write!(
        out,
        "<h3>Q-table of robot {} of repetition {} (Tables I and II)</h3>\n<div class=\"wide\"><table class=\"qtable\"><tr><th>context</th>",
        q.robot, q.rep
    );
    for a in &arms {
        let _ = write!(out, "<th>{}</th>", escape(a));
    }
    out.push_str("</tr>\n");
    for c in &q.contexts {
        let best = c.values.0.iter().map(|(_, v)| *v).fold(f64::MIN, f64::max);
        let _ = write!(out, "<tr><th>{}</th>", escape(&c.label));
        for (_, v) in &c.values.0 {
            let share = (v.abs() / extreme).min(1.0);
            let (r, g, b) = if *v >= 0.0 {
                (255.0 - 200.0 * share, 255.0 - 120.0 * share, 255.0)
            } else {
                (255.0, 255.0 - 170.0 * share, 255.0 - 170.0 * share)
            };
            let class = if *v == best { "num best" } else { "num" };
            let _ = write!(
                out,
                "<td class=\"{class}\" style=\"background:rgb({:.0},{:.0},{:.0})\">{v:.2}</td>",
                r, g, b
            );
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table></div>\n<p class=\"note\">Blue: positive values, red: negative, deeper the larger; outlined and bold: each context's best arm.</p>\n");
}

/// The population's spread: convergence shares and times, waits, caregiver load, and the
/// distribution of the robots' own convergence and vocabulary.
pub(super) fn population_section(out: &mut String, id: &str, name: &str, p: &PopulationSummary) {
    let _ = writeln!(out, "<h3>How the {} robots spread</h3>", p.robots);
    let moments = |m: &crate::report::population::Moments| {
        format!(
            "{:.1} ± {:.1} (min {:.0}, max {:.0})",
            m.mean, m.sd, m.min, m.max
        )
    };
    let mut rows: Vec<Vec<String>> = p
        .convergence
        .iter()
        .enumerate()
        .map(|(k, ph)| {
            vec![
                format!(
                    "phase {} ({}–{}): robots converging",
                    k + 1,
                    ph.phase_start,
                    ph.phase_end
                ),
                format!("{:.1} %", 100.0 * ph.converged),
            ]
        })
        .chain(p.convergence.iter().enumerate().map(|(k, ph)| {
            vec![
                format!("phase {}: their convergence (iteration)", k + 1),
                ph.iteration.as_ref().map_or("none".to_owned(), moments),
            ]
        }))
        .collect();
    rows.push(vec![
        "steps waiting for a busy caregiver".to_owned(),
        moments(&p.waits),
    ]);
    let load = &p.caregiver_load;
    rows.push(vec![
        "caregivers; requests answered per caregiver and step; peak in one step".to_owned(),
        format!(
            "{}; {:.2}; {}",
            load.caregivers, load.requests_per_step, load.peak
        ),
    ]);
    rows.push(vec![
        "objects handed from memory that failed the robot".to_owned(),
        format!("{:.1} %", 100.0 * load.misled),
    ]);
    table(out, &["measure", "value"], &rows);
    out.push_str("<div class=\"pair\">\n");
    for (k, ph) in p.convergence.iter().enumerate() {
        if ph.histogram.iter().all(|&n| n == 0) {
            continue;
        }
        let bins: Vec<(String, f64)> = ph
            .histogram
            .iter()
            .enumerate()
            .map(|(i, &n)| {
                let offset = (i as u32).saturating_mul(CONVERGENCE_BIN);
                (
                    format!("{}", ph.phase_start.saturating_add(offset)),
                    n as f64,
                )
            })
            .collect();
        let x_label =
            format!("convergence iteration (bins of {CONVERGENCE_BIN}, first iteration shown)");
        let svg = figures::histogram(&bins, &x_label, "robots");
        let caption = format!(
            "{}, phase {}: when the robots' own curves converge; {:.1} % of the robots converge in the phase.",
            escape(name),
            k + 1,
            100.0 * ph.converged
        );
        figure(
            out,
            &format!("{id}convergence-{name}-{}", k + 1),
            &svg,
            &caption,
        );
    }
    let bins: Vec<(String, f64)> = p
        .vocabulary_histogram
        .0
        .iter()
        .map(|(size, n)| (size.clone(), *n))
        .collect();
    let svg = figures::histogram(&bins, "grounded words", "robots");
    figure(
        out,
        &format!("{id}vocabulary-{name}"),
        &svg,
        &format!(
            "{}: how many robots end with each vocabulary size.",
            escape(name)
        ),
    );
    out.push_str("</div>\n");
}

/// The verb model's figures (Fig. 6 and Fig. 8) and measures.
pub(super) fn verbs_section(out: &mut String, id: &str, scenario: &str, c: &ConditionSummary) {
    let Some(v) = &c.verb_model else {
        return;
    };
    let title = format!("{scenario} / {}", c.name);
    out.push_str("<h3>The verb model's test phase</h3>\n");
    let mm = |x: Option<f64>| x.map_or("-".to_owned(), |x| format!("{:.1} mm", 1000.0 * x));
    let number = |x: Option<f64>| x.map_or("-".to_owned(), |x| format!("{x:.2}"));
    let rows = vec![
        vec![
            "end-effector error on trained commands, per step".to_owned(),
            mm(v.trained_error_m),
        ],
        vec![
            "end-effector error at the end, novel verb-noun pairs".to_owned(),
            mm(v.generalisation_error_m),
        ],
        vec![
            "silhouette of noun-only against verb-only trajectories (PCA plane)".to_owned(),
            number(v.noun_verb_silhouette),
        ],
        vec![
            "noun-only trajectories ending nearest their object".to_owned(),
            v.nouns_toward_object
                .map_or("-".to_owned(), |x| format!("{:.0} %", 100.0 * x)),
        ],
        vec![
            "verb-only distance to the learned mean, in learned spreads".to_owned(),
            number(v.verb_mean_ratio),
        ],
        vec![
            "labels heard per robot (distinct)".to_owned(),
            format!("{:.1} ({:.1})", v.labels, v.demonstrations),
        ],
    ];
    table(out, &["measure (mean over robots)", "value"], &rows);
    figure(
        out,
        &format!("{id}paths-{}", c.name),
        &paths_figure(&title, v),
        "Fig. 6: for give (top) and take (bottom), rep 0's demonstrated end-effector paths (solid) against the paths its model generates for the same commands (dashed), seen from above, from the front and from the side; metres.",
    );
    figure(
        out,
        &format!("{id}words-{}", c.name),
        &words_figure(&title, v),
        "Fig. 8: rep 0's trajectories for single words in the plane of the first two principal components of all single-word trajectories; nouns blue, verbs red.",
    );
}

/// Fig. 7 and the tests between conditions.
pub(super) fn vocabulary_section(
    out: &mut String,
    id: &str,
    conditions: &[ConditionSummary],
    tests: &[TestSummary],
    untested: Option<&str>,
) {
    let bars: Vec<VocabularyBar> = conditions
        .iter()
        .map(|c| VocabularyBar {
            name: &c.name,
            nouns: c.vocabulary.nouns.mean,
            verbs: c.vocabulary.verbs.mean,
            sd: c.vocabulary.total.sd,
        })
        .collect();
    out.push_str("<h2>Vocabulary (Fig. 7)</h2>\n");
    legend(
        out,
        &[
            "nouns (object names)".to_owned(),
            "verbs (action names)".to_owned(),
        ],
    );
    figure(
        out,
        &format!("{id}vocabulary"),
        &figures::vocabulary(&bars),
        "Fig. 7: grounded words per robot at the end of the run, nouns and verbs stacked; error bars: one standard deviation of the total over robots.",
    );
    if let Some(why) = untested {
        let _ = writeln!(
            out,
            "<p class=\"note\">No tests between conditions: {}.</p>",
            escape(why)
        );
    }
    if tests.is_empty() {
        return;
    }
    let interval =
        |ci: Option<[f64; 2]>| ci.map_or("-".to_owned(), |[lo, hi]| format!("[{lo:.2}, {hi:.2}]"));
    let rows: Vec<Vec<String>> = tests
        .iter()
        .map(|t| {
            vec![
                escape(&t.metric),
                format!("{} vs {}", escape(&t.a), escape(&t.b)),
                format!(
                    "{} vs {} {}",
                    t.n_a,
                    t.n_b,
                    match t.unit {
                        TestUnit::Repetition => "repetitions",
                        TestUnit::CaregiverGroup => "caregiver groups",
                    }
                ),
                format!("{:.2} vs {:.2}", t.mean_a, t.mean_b),
                t.t.map_or("-".to_owned(), |t| format!("{t:.2}")),
                t.df.map_or("-".to_owned(), |d| format!("{d:.1}")),
                format!("{:.2e}", t.p),
                format!("{:.2} {}", t.difference, interval(t.difference_ci95)),
                format!(
                    "{} {}",
                    t.hedges_g.map_or("-".to_owned(), |g| format!("{g:.2}")),
                    interval(t.hedges_g_ci95)
                ),
            ]
        })
        .collect();
    table(
        out,
        &[
            "measure",
            "conditions",
            "independent units",
            "means",
            "Welch t",
            "df",
            "p",
            "difference, words [95 % CI]",
            "Hedges' g [95 % CI]",
        ],
        &rows,
    );
    out.push_str("<p class=\"note\">Each sample is the mean of one independent unit: a repetition, or (in a world of one repetition) the robots one caregiver attends. Robots that share a caregiver are never counted as samples of their own.</p>\n");
}

/// The run's conditions, or one sweep point's, with what the page needs to draw them.
pub(super) struct Block<'a> {
    /// Prefix of the figures' ids, unique per block (`""` without a sweep).
    pub id: String,
    /// What follows a condition's name in `curves.csv` (`"[field=value ...]"` in a sweep).
    pub label: String,
    /// Repetitions per condition.
    pub reps: u32,
    /// The conditions.
    pub conditions: &'a [ConditionSummary],
    /// The tests between them.
    pub tests: &'a [TestSummary],
    /// Why there are none, if so.
    pub untested: Option<&'a str>,
}

/// A block's conditions, one section each, then Fig. 7 and the tests.
pub(super) fn conditions_section(out: &mut String, scenario: &str, block: &Block, curves: &Curves) {
    for c in block.conditions {
        let _ = writeln!(out, "<h2>Condition {}</h2>", escape(&c.name));
        let name = format!("{}{}", c.name, block.label);
        match curves.names.iter().position(|n| *n == name) {
            Some(k) => reward_section(out, &block.id, c, &curves.curves[k], block.reps),
            None => {
                let _ = writeln!(
                    out,
                    "<p class=\"note\">No curve for {} in curves.csv.</p>",
                    escape(&name)
                );
            }
        }
        qtable_section(out, &c.qtable);
        if c.population.robots as u64 > u64::from(block.reps) {
            population_section(out, &block.id, &c.name, &c.population);
        }
        verbs_section(out, &block.id, scenario, c);
    }
    vocabulary_section(
        out,
        &block.id,
        block.conditions,
        block.tests,
        block.untested,
    );
}
