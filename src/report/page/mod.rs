//! `report.html`: the paper's figures and tables from a run's outputs, on one self-contained
//! page (inline SVG and CSS, nothing fetched; one small script only counts what is drawn),
//! and the run's provenance.

mod figures;
mod paper;

use super::comparison::{TestSummary, Unit};
use super::population::{CONVERGENCE_BIN, PopulationSummary};
use super::summary::{ConditionSummary, Curves, PointSummary, QTableSummary, Summary};
use super::verb_plot::{paths_figure, words_figure};
use figures::{Band, Mark, VocabularyBar, css, series_style};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// How a run's outputs came to be: `provenance.json`, beside `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The motorlex version that ran.
    pub motorlex: String,
    /// The scenario file, as given on the command line.
    pub scenario: String,
    /// The hash of the compiled scenario (every point, flags applied), as checkpoints carry it.
    pub scenario_hash: String,
    /// The command line, program name first.
    pub command: Vec<String>,
}

/// `text` with the characters HTML gives a meaning escaped.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// An SVG document made an inline element: its XML declaration, if any, dropped.
fn inline(svg: &str) -> &str {
    svg.find("<svg").map_or(svg, |at| &svg[at..])
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1100px;margin:1.5em auto;padding:0 1em;color:#222}\
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}h3{margin-top:1.4em}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto;display:block}\
figcaption{font-size:.9em;color:#444;margin-top:.3em}\
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}td,th{border:1px solid #ccc;padding:.25em .5em;text-align:left}\
th{background:#f4f4f4}td.num{text-align:right;font-variant-numeric:tabular-nums}\
td.best{outline:2px solid #000;outline-offset:-2px;font-weight:bold}\
ul.legend{list-style:none;padding:0;margin:.3em 0;font-size:.9em;columns:2}\
ul.legend li{margin:.1em 0}ul.legend span{display:inline-block;width:1.6em;height:.7em;margin-right:.4em;vertical-align:middle}\
ul.legend span.dashed{background-image:linear-gradient(90deg,#fff 50%,transparent 50%);background-size:.5em 100%}\
.note{color:#555;font-size:.9em}.wide{overflow-x:auto}\
.pair{display:grid;grid-template-columns:repeat(auto-fit,minmax(420px,1fr));gap:0 1.5em}";

/// Writes a `<figure>` holding `svg` and a caption.
fn figure(out: &mut String, id: &str, svg: &str, caption: &str) {
    let _ = writeln!(
        out,
        "<figure class=\"figure\" id=\"{}\">{}<figcaption>{caption}</figcaption></figure>",
        escape(id),
        inline(svg)
    );
}

/// Writes a table of rows of cells already escaped.
fn table(out: &mut String, header: &[&str], rows: &[Vec<String>]) {
    out.push_str("<table><tr>");
    for h in header {
        let _ = write!(out, "<th>{}</th>", escape(h));
    }
    out.push_str("</tr>\n");
    for row in rows {
        out.push_str("<tr>");
        for cell in row {
            let _ = write!(out, "<td>{cell}</td>");
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
}

/// Writes a legend: one entry per series, in its colour.
fn legend(out: &mut String, labels: &[String]) {
    out.push_str("<ul class=\"legend\">");
    for (k, label) in labels.iter().enumerate() {
        let (colour, dashed) = series_style(k);
        let class = if dashed { " class=\"dashed\"" } else { "" };
        let _ = write!(
            out,
            "<li><span{class} style=\"background-color:{}\"></span>{}</li>",
            css(colour),
            escape(label)
        );
    }
    out.push_str("</ul>\n");
}

/// Iteration spans where the caregiver is away, within `iterations`.
fn absences(c: &ConditionSummary) -> Vec<(u32, u32)> {
    let schedule = &c.caregiver_presence;
    let mut spans = Vec::new();
    let mut start = (!schedule.present_at(1)).then_some(1);
    for i in 2..=c.iterations {
        match (start, schedule.present_at(i)) {
            (None, false) => start = Some(i),
            (Some(s), true) => {
                spans.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        spans.push((s, c.iterations));
    }
    spans
}

/// Fig. 5 for one condition, with the table of its convergence.
fn reward_section(
    out: &mut String,
    c: &ConditionSummary,
    curve: &[(f64, f64)],
    robots: usize,
    reps: u32,
) {
    let changes: Vec<Mark> = c
        .caregiver_presence
        .changes
        .iter()
        .filter(|ch| ch.at > 1 && ch.at <= c.iterations)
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
    let over = if robots as u64 == u64::from(reps) {
        format!("{reps} repetitions")
    } else {
        format!("{robots} robots of {reps} repetition(s)")
    };
    let svg = figures::reward(&band, &absences(c), &changes, &converged);
    let caption = format!(
        "Fig. 5 ({}): mean moving-average reward (blue line) with a band of one standard deviation across {over}. Grey: the caregiver is away; grey lines: the caregiver leaves or comes back; red dashed lines: where each phase's mean curve converges (first reaches 90 % of the phase's final value from its low point).",
        escape(&c.name)
    );
    figure(out, &format!("reward-{}", c.name), &svg, &caption);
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
fn qtable_section(out: &mut String, q: &QTableSummary) {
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
fn population_section(out: &mut String, name: &str, p: &PopulationSummary) {
    let _ = writeln!(out, "<h3>How the {} robots spread</h3>", p.robots);
    let moments = |m: &super::population::Moments| {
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
                let start = ph.phase_start + i as u32 * CONVERGENCE_BIN;
                (format!("{start}"), n as f64)
            })
            .collect();
        let svg = figures::histogram(
            &bins,
            "convergence iteration (bins of 10, first iteration shown)",
            "robots",
        );
        let caption = format!(
            "{}, phase {}: when the robots' own curves converge; {:.1} % of the robots converge in the phase.",
            escape(name),
            k + 1,
            100.0 * ph.converged
        );
        figure(
            out,
            &format!("convergence-{name}-{}", k + 1),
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
        &format!("vocabulary-{name}"),
        &svg,
        &format!(
            "{}: how many robots end with each vocabulary size.",
            escape(name)
        ),
    );
    out.push_str("</div>\n");
}

/// The verb model's figures (Fig. 6 and Fig. 8) and measures.
fn verbs_section(out: &mut String, scenario: &str, c: &ConditionSummary) {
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
        &format!("paths-{}", c.name),
        &paths_figure(&title, v),
        "Fig. 6: for give (top) and take (bottom), rep 0's demonstrated end-effector paths (solid) against the paths its model generates for the same commands (dashed), seen from above; metres.",
    );
    figure(
        out,
        &format!("words-{}", c.name),
        &words_figure(&title, v),
        "Fig. 8: rep 0's trajectories for single words in the plane of the first two principal components of all single-word trajectories; nouns blue, verbs red.",
    );
}

/// Fig. 7 and the tests between conditions.
fn vocabulary_section(
    out: &mut String,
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
        "vocabulary",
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
                        Unit::Repetition => "repetitions",
                        Unit::CaregiverGroup => "caregiver groups",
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

/// A measure read from a condition's summary, where it has one.
type Read = Box<dyn Fn(&ConditionSummary) -> Option<f64>>;

/// The value of a sweep point's first axis.
fn first_value(p: &PointSummary) -> String {
    p.parameters
        .0
        .first()
        .map_or(String::new(), |(_, v)| v.to_string())
}

/// The series a condition of a sweep point belongs to: its name, and the values of the
/// other axes.
fn series_key(p: &PointSummary, c: &ConditionSummary) -> String {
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
fn sweep_section(out: &mut String, summary: &Summary) {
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

/// One point's (or the run's) conditions, one section each, then Fig. 7 and the tests.
fn conditions_section(
    out: &mut String,
    summary: &Summary,
    conditions: &[ConditionSummary],
    curves: &[Vec<(f64, f64)>],
    tests: &[TestSummary],
    untested: Option<&str>,
) {
    for (c, curve) in conditions.iter().zip(curves) {
        let _ = writeln!(out, "<h2>Condition {}</h2>", escape(&c.name));
        reward_section(out, c, curve, c.population.robots, summary.reps);
        qtable_section(out, &c.qtable);
        if c.population.robots as u64 > u64::from(summary.reps) {
            population_section(out, &c.name, &c.population);
        }
        verbs_section(out, &summary.scenario, c);
    }
    vocabulary_section(out, conditions, tests, untested);
}

/// Counts, once the page is drawn, the figures and those whose SVG holds marks over an area
/// (`data-figures`, `data-drawn` on the body), for a browser test to read.
const SELF_CHECK: &str = "<script>(function(){var f=document.querySelectorAll('figure.figure'),d=0;\
f.forEach(function(x){var s=x.querySelector('svg');if(!s)return;var b=s.getBBox();\
var m=s.querySelectorAll('polyline,path,rect,circle,polygon,line').length;if(b.width>0&&b.height>0&&m>2)d++;});\
document.body.setAttribute('data-figures',f.length);document.body.setAttribute('data-drawn',d);})();</script>\n";

/// The whole page, from a run's summary, its curves and (where recorded) its provenance.
pub fn page(summary: &Summary, curves: &Curves, provenance: Option<&Provenance>) -> String {
    let mut out = String::with_capacity(1 << 16);
    let title = format!("motorlex report: {}", summary.scenario);
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{STYLE}</style></head><body>\n<h1>{}</h1>\n",
        escape(&title),
        escape(&title)
    );
    let _ = writeln!(
        out,
        "<p>Seed {}, {} repetition(s) per condition{}. The figures follow the paper's numbering (Lemhaouri et al., ICRA 2026).</p>",
        summary.seed,
        summary.reps,
        if summary.points.is_empty() {
            String::new()
        } else {
            format!(", {} sweep points", summary.points.len())
        }
    );
    let paper = paper::rows(summary);
    if !paper.is_empty() {
        out.push_str("<h2>The paper and this run</h2>\n");
        let rows: Vec<Vec<String>> = paper
            .iter()
            .map(|r| r.iter().map(|c| escape(c)).collect())
            .collect();
        table(&mut out, &["measure", "paper", "this run"], &rows);
    }
    if summary.points.is_empty() {
        conditions_section(
            &mut out,
            summary,
            &summary.conditions,
            &curves.curves,
            &summary.tests,
            summary.untested.as_deref(),
        );
    } else {
        sweep_section(&mut out, summary);
        let mut offset = 0;
        for p in &summary.points {
            let values: Vec<String> = p
                .parameters
                .0
                .iter()
                .map(|(f, v)| format!("{f} = {v}"))
                .collect();
            let _ = writeln!(
                out,
                "<h2 class=\"point\">Sweep point {}</h2>",
                escape(&values.join(", "))
            );
            let n = p.conditions.len();
            let curves = curves.curves.get(offset..offset + n).unwrap_or(&[]);
            offset += n;
            conditions_section(
                &mut out,
                summary,
                &p.conditions,
                curves,
                &p.tests,
                p.untested.as_deref(),
            );
        }
    }
    out.push_str("<h2>Provenance</h2>\n");
    let mut rows = vec![
        vec!["scenario".to_owned(), escape(&summary.scenario)],
        vec!["seed".to_owned(), summary.seed.to_string()],
    ];
    match provenance {
        Some(p) => {
            rows.push(vec!["scenario file".to_owned(), escape(&p.scenario)]);
            rows.push(vec![
                "compiled scenario hash".to_owned(),
                escape(&p.scenario_hash),
            ]);
            rows.push(vec!["motorlex version".to_owned(), escape(&p.motorlex)]);
            rows.push(vec![
                "command line".to_owned(),
                format!("<code>{}</code>", escape(&p.command.join(" "))),
            ]);
        }
        None => rows.push(vec![
            "command line".to_owned(),
            "not recorded (no provenance.json)".to_owned(),
        ]),
    }
    if let Some(fork) = &summary.forked_from {
        rows.push(vec![
            "forked from".to_owned(),
            escape(&format!(
                "{} at step {}: {}",
                fork.run,
                fork.step,
                fork.changes.join(", ")
            )),
        ]);
    }
    table(&mut out, &["what", "value"], &rows);
    out.push_str(SELF_CHECK);
    out.push_str("</body></html>\n");
    out
}
