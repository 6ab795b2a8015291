//! Measures per group, in mixed populations: each robot group's curve, convergence and
//! vocabulary, and paired tests between robot groups on repetitions.
//!
//! The unit of a test between groups is the repetition: each repetition gives one mean per
//! group, and the two means of a repetition are a pair (groups of one world may share
//! caregivers, tables and the clock), so the test is the paired t-test of their differences.

use super::comparison::TestUnit;
use super::summary::{Dist, PhaseSummary, Vocabulary, round};
use super::text::dist;
use super::verbs::{VerbModelSummary, verb_summary};
use crate::experiment::RobotResult;
use crate::scenario::{Groups, Setup};
use crate::stats::{convergence, moving_average, paired};
use serde::{Deserialize, Serialize};

/// One robot group of a condition, measured on its own robots.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupSummary {
    /// The group's name.
    pub name: String,
    /// Its robots per repetition.
    pub robots: u32,
    /// The caregiver group that attends it.
    pub caregiver_group: String,
    /// The gestures its robots make, by verb.
    pub gestures: Vec<String>,
    /// Moving-average reward per iteration, averaged over its robots of every repetition.
    pub reward_curve: Vec<f64>,
    /// Convergence of that curve per phase of its caregivers' presence.
    pub convergence: Vec<PhaseSummary>,
    /// Its robots' vocabulary sizes.
    pub vocabulary: Vocabulary,
    /// Steps its robots spent waiting for a busy caregiver, on average.
    pub waits: f64,
    /// Its robots' body, as the scenario names it.
    #[serde(default)]
    pub body: String,
    /// Its robots' verb models, measured as the condition's are (robot 0's commands are in
    /// the condition's only); absent without a verb model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verb_model: Option<VerbModelSummary>,
}

/// A paired test of one measure between two robot groups of a condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupTest {
    /// What is compared: `vocabulary.total`, `.nouns`, `.verbs` (words),
    /// `convergence.first_phase` (iterations), or `verb_model.trained_error_m`,
    /// `.generalisation_error_m` (metres).
    pub metric: String,
    /// First group.
    pub a: String,
    /// Second group.
    pub b: String,
    /// Which test: `paired_t`.
    pub test: String,
    /// What one pair is: a repetition's mean of each group.
    pub unit: TestUnit,
    /// Pairs (repetitions).
    pub n: usize,
    /// Mean of `a`'s repetition means.
    pub mean_a: f64,
    /// Mean of `b`'s repetition means.
    pub mean_b: f64,
    /// t statistic (null when every repetition differs alike).
    pub t: Option<f64>,
    /// Degrees of freedom, n - 1.
    pub df: f64,
    /// Two-sided p-value.
    pub p: f64,
    /// `mean_a - mean_b`, in the metric's unit.
    pub difference: f64,
    /// Its 95 % confidence interval (null with `t`).
    pub difference_ci95: Option<[f64; 2]>,
    /// Cohen's d_z: the difference in standard deviations of the repetitions' differences
    /// (null with `t`).
    pub cohen_dz: Option<f64>,
}

impl GroupTest {
    /// How the metric is shown to people: the factor from its unit and the unit's name
    /// (metres are shown in millimetres; counts and iterations as they are).
    pub fn shown_in(&self) -> (f64, &'static str) {
        if self.metric.ends_with("_m") {
            (1000.0, " mm")
        } else {
            (1.0, "")
        }
    }
}

/// How to read a measure from a robot's result (`None`: the robot has none).
type Measure<'a> = Box<dyn Fn(&RobotResult) -> Option<f64> + 'a>;

/// The measures tested between groups in condition `condition`: the vocabulary sizes, when a
/// robot's own curve converges in the first phase of its caregivers' presence (a robot whose
/// curve never does counts the phase's last iteration), and with a verb model its errors on
/// trained and on novel commands.
fn measures(setup: &Setup, condition: usize) -> Vec<(&'static str, Measure<'_>)> {
    let converges = move |r: &RobotResult| {
        let params = setup.robot_of(r.id.index);
        let rewards: Vec<f32> = r.steps.iter().map(|s| s.reward(params)).collect();
        let mut curve = Vec::new();
        moving_average(&rewards, setup.window as usize, &mut curve);
        let presence = setup.presence_of(condition, setup.caregiver_for(r.id.index));
        let (start, end) = presence.phases(setup.iterations)[0];
        Some(convergence(&curve, start as usize, end as usize).unwrap_or(end as usize) as f64)
    };
    let mut measures: Vec<(&'static str, Measure<'_>)> = vec![
        (
            "vocabulary.total",
            Box::new(|r| Some(f64::from(r.nouns + r.verbs))),
        ),
        ("vocabulary.nouns", Box::new(|r| Some(f64::from(r.nouns)))),
        ("vocabulary.verbs", Box::new(|r| Some(f64::from(r.verbs)))),
        ("convergence.first_phase", Box::new(converges)),
    ];
    if setup.verb_model.is_some() {
        let trained: Measure = Box::new(|r| r.verb_model.as_ref()?.measures.trained_error_m);
        let novel: Measure = Box::new(|r| r.verb_model.as_ref()?.measures.generalisation_error_m);
        measures.push(("verb_model.trained_error_m", trained));
        measures.push(("verb_model.generalisation_error_m", novel));
    }
    measures
}

/// Every robot group of condition `condition` (`robots` in (rep, robot) order), measured.
pub fn group_summaries(
    setup: &Setup,
    condition: usize,
    robots: &[RobotResult],
) -> Vec<GroupSummary> {
    let Some(groups) = &setup.groups else {
        return Vec::new();
    };
    (groups.robots.iter().enumerate())
        .map(|(g, group)| {
            let members: Vec<&RobotResult> = members(groups, g, robots).collect();
            let curve = mean_curve(setup, &members);
            let carers = &groups.caregivers[group.caregiver_group];
            let presence = setup.presence_of(condition, carers.first);
            let convergence = (presence.phases(setup.iterations).iter())
                .map(|&(start, end)| PhaseSummary {
                    phase_start: start,
                    phase_end: end,
                    iteration: convergence(&curve, start as usize, end as usize).map(|i| i as f64),
                    failures_before_first_success: super::summary::failures_before_first_success(
                        setup,
                        members.iter().copied(),
                        start,
                        end,
                    ),
                })
                .collect();
            let of = |value: fn(&RobotResult) -> u32| {
                Dist::of(members.iter().map(|r| value(r)).collect())
            };
            let waits = members.iter().map(|r| f64::from(r.waits)).sum::<f64>();
            GroupSummary {
                name: group.name.clone(),
                robots: group.count,
                caregiver_group: carers.name.clone(),
                gestures: (setup.gestures_of(condition, group.first).iter())
                    .map(|g| g.verb().to_owned())
                    .collect(),
                reward_curve: curve.iter().map(|&x| round(x, 6)).collect(),
                convergence,
                vocabulary: Vocabulary {
                    total: of(|r| r.nouns + r.verbs),
                    nouns: of(|r| r.nouns),
                    verbs: of(|r| r.verbs),
                },
                waits: round(waits / members.len().max(1) as f64, 6),
                body: setup.body_of(group.first).name.clone(),
                verb_model: verb_summary(setup, members.iter().copied(), false),
            }
        })
        .collect()
}

/// Paired tests of every measure between every pair of robot groups of condition
/// `condition`, on repetitions; none with fewer than two repetitions.
pub fn group_tests(
    setup: &Setup,
    condition: usize,
    reps: u32,
    robots: &[RobotResult],
) -> Vec<GroupTest> {
    let Some(groups) = &setup.groups else {
        return Vec::new();
    };
    let pair = |(lo, hi): (f64, f64)| [round(lo, 6), round(hi, 6)];
    // Each group's repetition means of each measure, once.
    let measures: Vec<(&str, Vec<Vec<Option<f64>>>)> = (measures(setup, condition).into_iter())
        .map(|(metric, value)| {
            let per_group = (0..groups.robots.len())
                .map(|g| rep_means(groups, g, reps, robots, &value))
                .collect();
            (metric, per_group)
        })
        .collect();
    let mut out = Vec::new();
    for a in 0..groups.robots.len() {
        for b in a + 1..groups.robots.len() {
            for (metric, means) in &measures {
                // Pairs of the repetitions that have robots of both groups.
                let (sample_a, sample_b): (Vec<f64>, Vec<f64>) = (means[a].iter())
                    .zip(&means[b])
                    .filter_map(|(a, b)| a.zip(*b))
                    .unzip();
                let Some(c) = paired(&sample_a, &sample_b) else {
                    continue;
                };
                out.push(GroupTest {
                    metric: (*metric).to_owned(),
                    a: groups.robots[a].name.clone(),
                    b: groups.robots[b].name.clone(),
                    test: "paired_t".to_owned(),
                    unit: TestUnit::Repetition,
                    n: c.n,
                    mean_a: round(c.means.0, 6),
                    mean_b: round(c.means.1, 6),
                    t: c.t.map(|t| round(t, 6)),
                    df: c.df,
                    p: c.p,
                    difference: round(c.difference, 6),
                    difference_ci95: c.difference_ci.map(pair),
                    cohen_dz: c.cohen_dz.map(|d| round(d, 6)),
                });
            }
        }
    }
    out
}

/// The robots of robot group `group`, in (rep, robot) order.
fn members<'r>(
    groups: &'r Groups,
    group: usize,
    robots: &'r [RobotResult],
) -> impl Iterator<Item = &'r RobotResult> {
    robots
        .iter()
        .filter(move |r| groups.robot_group(r.id.index) == group)
}

/// The mean moving-average reward curve of `robots`.
fn mean_curve(setup: &Setup, robots: &[&RobotResult]) -> Vec<f64> {
    let iterations = setup.iterations as usize;
    let mut sum = vec![0.0; iterations];
    let mut curve = Vec::with_capacity(iterations);
    for r in robots {
        let params = setup.robot_of(r.id.index);
        let rewards: Vec<f32> = r.steps.iter().map(|s| s.reward(params)).collect();
        moving_average(&rewards, setup.window as usize, &mut curve);
        for (total, x) in sum.iter_mut().zip(&curve) {
            *total += x;
        }
    }
    let n = robots.len().max(1) as f64;
    sum.into_iter().map(|total| total / n).collect()
}

/// The mean of `value` over group `group`'s robots in each of `reps` repetitions, by
/// repetition (`None` for one without such robots).
fn rep_means(
    groups: &Groups,
    group: usize,
    reps: u32,
    robots: &[RobotResult],
    value: &Measure,
) -> Vec<Option<f64>> {
    let mut sums = vec![(0.0, 0u32); reps as usize];
    for r in members(groups, group, robots) {
        if let (Some(sum), Some(x)) = (sums.get_mut(r.id.rep as usize), value(r)) {
            sum.0 += x;
            sum.1 += 1;
        }
    }
    (sums.into_iter())
        .map(|(s, n)| (n > 0).then(|| s / f64::from(n)))
        .collect()
}

/// The human summary's lines for a condition's groups and the tests between them.
pub(super) fn group_lines(groups: &[GroupSummary], tests: &[GroupTest]) -> Vec<String> {
    let mut lines = Vec::new();
    for g in groups {
        let phases: Vec<String> = (g.convergence.iter())
            .map(|p| p.iteration.map_or("-".to_owned(), |i| format!("{i}")))
            .collect();
        let gestures = match g.gestures.as_slice() {
            [] => "words only".to_owned(),
            verbs => verbs.join(", "),
        };
        let verbs = (g.verb_model.as_ref())
            .and_then(|v| v.trained_error_m)
            .map_or(String::new(), |e| {
                format!("; trained commands' error {:.2} mm", 1000.0 * e)
            });
        lines.push(format!(
            "group {} ({} a rep, body {}, attended by {}; {gestures}): nouns {}, verbs {}; convergence {}{verbs}",
            g.name,
            g.robots,
            g.body,
            g.caregiver_group,
            dist(&g.vocabulary.nouns),
            dist(&g.vocabulary.verbs),
            phases.join(", "),
        ));
    }
    let number = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{v:.2}"));
    for t in tests {
        let (k, unit) = t.shown_in();
        let ci = (t.difference_ci95).map_or("-".to_owned(), |[lo, hi]| {
            format!("[{:.2}, {:.2}]{unit}", k * lo, k * hi)
        });
        lines.push(format!(
            "{}: {} vs {}, {} paired repetitions: means {:.2} vs {:.2}{unit}; paired t = {}, p = {:.2e}; difference {:.2}{unit}, 95 % CI {ci}; d_z {}",
            t.metric,
            t.a,
            t.b,
            t.n,
            k * t.mean_a,
            k * t.mean_b,
            number(t.t),
            t.p,
            k * t.difference,
            number(t.cohen_dz),
        ));
    }
    lines
}
