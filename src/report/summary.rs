//! The contents of `summary.json` (schema 1), computed from the robots' results.

use super::comparison::{TestSummary, tests, unit};
use super::groups::{GroupSummary, GroupTest, group_summaries, group_tests};
use super::growth::{VocabularyGrowth, growth};
use super::lineage::{LineageSummary, lineage_summary};
use super::population::{PopulationSummary, RobotRow, curves as curve_pass, population};
use super::verbs::{VerbModelSummary, verb_summary};
use crate::caregiver::PresenceSchedule;
use crate::experiment::{RobotResult, WorldResults};
use crate::lexicon::Gesture;
use crate::robot::Arm;
use crate::scenario::{AxisValue, Setup};
use crate::stats::{convergence, mean_sd};
use serde::de::{Deserializer, MapAccess, Visitor};
use serde::ser::{Serialize, Serializer};
use serde::{Deserialize, Serialize as DeriveSerialize};

/// Keys and values serialized as a JSON object in this order.
#[derive(Clone, Debug, PartialEq)]
pub struct OrderedMap(pub Vec<(String, f64)>);

impl Serialize for OrderedMap {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|(k, v)| (k, v)))
    }
}

/// A sweep point's parameter values, serialized as a JSON object in axis order.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters(pub Vec<(String, AxisValue)>);

impl Serialize for Parameters {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|(k, v)| (k, v)))
    }
}

/// Reads a JSON object into its entries, in the order they are written.
struct Entries<V>(std::marker::PhantomData<V>);

impl<'de, V: Deserialize<'de>> Visitor<'de> for Entries<V> {
    type Value = Vec<(String, V)>;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an object")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut entries = Vec::with_capacity(map.size_hint().unwrap_or(0));
        while let Some(entry) = map.next_entry()? {
            entries.push(entry);
        }
        Ok(entries)
    }
}

impl<'de> Deserialize<'de> for OrderedMap {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(Entries(std::marker::PhantomData))
            .map(Self)
    }
}

impl<'de> Deserialize<'de> for Parameters {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(Entries(std::marker::PhantomData))
            .map(Self)
    }
}

/// `x` rounded to `decimals` decimals, for stable, readable output.
pub fn round(x: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    (x * scale).round() / scale
}

/// A distribution over robots: mean, sample sd, and each robot's value (rep-major).
#[derive(Clone, Debug, PartialEq, DeriveSerialize, Deserialize)]
pub struct Dist {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
    /// One value per robot of every rep, in (rep, robot) order; `per_rep` in `summary.json`,
    /// the field's name in schema 1, from when every repetition had one robot.
    #[serde(rename = "per_rep")]
    pub per_robot: Vec<u32>,
}

impl Dist {
    pub(super) fn of(values: Vec<u32>) -> Self {
        let (mean, sd) = mean_sd(&values.iter().map(|&v| f64::from(v)).collect::<Vec<_>>());
        Self {
            mean: round(mean, 6),
            sd: round(sd, 6),
            per_robot: values,
        }
    }
}

/// Vocabulary sizes: grounded nouns, verbs, and both.
#[derive(Clone, Debug, PartialEq, DeriveSerialize, Deserialize)]
pub struct Vocabulary {
    /// Nouns plus verbs.
    pub total: Dist,
    /// Object names.
    pub nouns: Dist,
    /// Action names.
    pub verbs: Dist,
}

/// One phase of a condition and its convergence.
#[derive(Clone, Debug, PartialEq, DeriveSerialize, Deserialize)]
pub struct PhaseSummary {
    /// First iteration of the phase (1-based).
    pub phase_start: u32,
    /// Last iteration of the phase.
    pub phase_end: u32,
    /// Convergence time of the mean curve in this phase, or null.
    pub iteration: Option<f64>,
    /// Per need, the mean number of failed iterations before its first success in the phase
    /// (a robot without success counts all its failures for that need).
    pub failures_before_first_success: OrderedMap,
}

/// One context row of the rep-0 Q-table.
#[derive(Clone, Debug, PartialEq, DeriveSerialize, Deserialize)]
pub struct ContextRow {
    /// The need, the caregiver's presence, and objects out of reach if any.
    pub label: String,
    /// Q-value per arm, in column order.
    pub values: OrderedMap,
}

/// The Q-table of one robot, as in the paper's Tables I and II.
#[derive(Clone, Debug, PartialEq, DeriveSerialize, Deserialize)]
pub struct QTableSummary {
    /// Repetition.
    pub rep: u32,
    /// Robot within the repetition.
    pub robot: u32,
    /// Rows in the order the contexts were met.
    pub contexts: Vec<ContextRow>,
}

/// Everything measured for one condition.
#[derive(Clone, Debug, PartialEq, DeriveSerialize, Deserialize)]
pub struct ConditionSummary {
    /// Condition name.
    pub name: String,
    /// Iterations per robot.
    pub iterations: u32,
    /// Moving-average window.
    pub window: u32,
    /// Moving-average reward per iteration, averaged over every robot of every rep.
    pub reward_curve: Vec<f64>,
    /// Convergence per phase.
    pub convergence: Vec<PhaseSummary>,
    /// When the caregiver is there (its comings and goings split the phases).
    pub caregiver_presence: PresenceSchedule,
    /// Vocabulary sizes.
    pub vocabulary: Vocabulary,
    /// How the vocabulary grows over the iterations.
    pub vocabulary_growth: VocabularyGrowth,
    /// The Q-table of robot 0 of rep 0.
    pub qtable: QTableSummary,
    /// How the robots spread: curves, vocabularies, convergence, waits, caregiver load.
    pub population: PopulationSummary,
    /// The verb model's test phase, in scenarios with a verb model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub verb_model: Option<VerbModelSummary>,
    /// The generation's measures, in scenarios with generations.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lineage: Option<LineageSummary>,
    /// Each robot group measured on its own, in populations with groups.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub groups: Vec<GroupSummary>,
    /// Paired tests between every two robot groups, on repetitions (none with one).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub group_tests: Vec<GroupTest>,
}

/// `summary.json`, schema 1.
#[derive(Clone, Debug, PartialEq, DeriveSerialize, Deserialize)]
pub struct Summary {
    /// Schema version.
    pub schema: u32,
    /// Scenario name.
    pub scenario: String,
    /// Master seed.
    pub seed: u64,
    /// Repetitions per condition.
    pub reps: u32,
    /// One entry per condition, in file order.
    pub conditions: Vec<ConditionSummary>,
    /// Welch tests between every pair of conditions, on independent units.
    pub tests: Vec<TestSummary>,
    /// Why there are no tests between conditions although there are several; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub untested: Option<String>,
    /// With a sweep, one entry per grid point (and `conditions` and `tests` are empty);
    /// absent without one.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<PointSummary>,
    /// Where the run was forked from; absent for a run from the start.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub forked_from: Option<ForkedFrom>,
}

/// The run and checkpoint a forked run went on from, and what it changed.
#[derive(Clone, Debug, PartialEq, DeriveSerialize, Deserialize)]
pub struct ForkedFrom {
    /// The run folder forked.
    pub run: String,
    /// The step of its checkpoint.
    pub step: u64,
    /// The fields changed, as `FIELD=VALUE`.
    pub changes: Vec<String>,
}

/// The results of one point of a sweep.
#[derive(Clone, Debug, PartialEq, DeriveSerialize, Deserialize)]
pub struct PointSummary {
    /// The value of every swept field.
    pub parameters: Parameters,
    /// Repetitions per condition at this point (a sweep may vary them).
    pub reps: u32,
    /// One entry per condition, as in a run without a sweep.
    pub conditions: Vec<ConditionSummary>,
    /// Welch tests between every pair of conditions, on independent units.
    pub tests: Vec<TestSummary>,
    /// Why there are no tests between conditions although there are several; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub untested: Option<String>,
}

/// Mean and sd of the moving-average curve, per condition, for `curves.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct Curves {
    /// Condition names.
    pub names: Vec<String>,
    /// Per condition, (mean, sd) per iteration.
    pub curves: Vec<Vec<(f64, f64)>>,
}

/// Per need, the mean over `results` of the failed iterations before the need's first
/// success in the phase `start..=end`.
pub(super) fn failures_before_first_success<'r>(
    setup: &Setup,
    results: impl IntoIterator<Item = &'r RobotResult>,
    start: u32,
    end: u32,
) -> OrderedMap {
    let needs = setup.needs.len();
    let mut totals = vec![0u64; needs];
    let mut robots = 0usize;
    for r in results {
        robots += 1;
        let mut done = vec![false; needs];
        let phase = r
            .steps
            .iter()
            .skip(start as usize - 1)
            .take((end - start + 1) as usize);
        for s in phase {
            let n = usize::from(s.need());
            if s.satisfied() {
                done[n] = true;
            } else if !done[n] {
                totals[n] += 1;
            }
        }
    }
    let n = robots.max(1) as f64;
    OrderedMap(
        setup
            .needs
            .iter()
            .zip(totals)
            .map(|(name, t)| (name.clone(), round(t as f64 / n, 6)))
            .collect(),
    )
}

/// The label of a context: need, caregiver presence, and objects out of reach.
pub fn context_label(setup: &Setup, bits: u64) -> String {
    let needs = setup.needs.len();
    let need = (0..needs)
        .find(|&i| bits & (1 << i) != 0)
        .map_or("none", |i| setup.needs[i].as_str());
    let present = bits & (1 << needs) != 0;
    let mut label = format!(
        "{need}, caregiver {}",
        if present { "present" } else { "absent" }
    );
    let out: Vec<&str> = setup
        .objects
        .iter()
        .enumerate()
        .filter(|&(i, _)| bits & (1 << (needs + 1 + i)) == 0)
        .map(|(_, o)| setup.dictionary.text(o.name))
        .collect();
    if !out.is_empty() {
        label.push_str(&format!(", out of reach: {}", out.join(" ")));
    }
    label
}

/// The name of an arm as a column header.
pub fn arm_label(setup: &Setup, arm: Arm) -> String {
    match arm {
        Arm::Word(w) => setup.dictionary.text(w).to_owned(),
        Arm::Gesture(g) => Gesture::verb(g).to_owned(),
    }
}

/// Everything a run reports: `summary.json`, the curves and the per-robot rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// `summary.json`.
    pub summary: Summary,
    /// `curves.csv`.
    pub curves: Curves,
    /// `robots.csv`: per condition, one row per robot of every rep.
    pub robots: Vec<(String, Vec<RobotRow>)>,
}

/// Summarizes the results of every condition (`results[c]` in (rep, robot) order).
pub fn summarize(setup: &Setup, reps: u32, results: &[WorldResults]) -> Report {
    let mut conditions = Vec::new();
    let mut curves = Curves {
        names: Vec::new(),
        curves: Vec::new(),
    };
    let mut rows = Vec::new();
    for (index, (cond, batch)) in setup.conditions.iter().zip(results).enumerate() {
        let robots = &batch.robots;
        let phases = cond.presence.phases(setup.iterations);
        let pass = curve_pass(setup, robots, &phases);
        let (population, robot_rows) = population(setup, batch, &phases, &pass);
        rows.push((cond.name.clone(), robot_rows));
        let c = pass.mean_sd;
        let mean: Vec<f64> = c.iter().map(|&(m, _)| m).collect();
        let convergence = phases
            .iter()
            .map(|&(start, end)| PhaseSummary {
                phase_start: start,
                phase_end: end,
                iteration: convergence(&mean, start as usize, end as usize).map(|i| i as f64),
                failures_before_first_success: failures_before_first_success(
                    setup, robots, start, end,
                ),
            })
            .collect();
        let first = robots.first();
        let qtable = QTableSummary {
            rep: first.map_or(0, |r| r.id.rep),
            robot: first.map_or(0, |r| r.id.index),
            contexts: first
                .and_then(|r| r.table.as_ref())
                .map(|table| {
                    table
                        .rows
                        .iter()
                        .map(|(context, values)| ContextRow {
                            label: context_label(setup, context.bits),
                            values: OrderedMap(
                                table
                                    .arms
                                    .iter()
                                    .zip(values)
                                    .map(|(&a, &v)| (arm_label(setup, a), round(f64::from(v), 4)))
                                    .collect(),
                            ),
                        })
                        .collect()
                })
                .unwrap_or_default(),
        };
        conditions.push(ConditionSummary {
            name: cond.name.clone(),
            iterations: setup.iterations,
            window: setup.window,
            reward_curve: mean,
            convergence,
            caregiver_presence: cond.presence.clone(),
            vocabulary: Vocabulary {
                total: Dist::of(robots.iter().map(|r| r.nouns + r.verbs).collect()),
                nouns: Dist::of(robots.iter().map(|r| r.nouns).collect()),
                verbs: Dist::of(robots.iter().map(|r| r.verbs).collect()),
            },
            vocabulary_growth: growth(setup, robots),
            qtable,
            population,
            verb_model: verb_summary(setup, robots, true),
            lineage: lineage_summary(setup, batch),
            groups: group_summaries(setup, index, robots),
            group_tests: group_tests(setup, index, reps, robots),
        });
        curves.names.push(cond.name.clone());
        curves.curves.push(c);
    }
    let (tests, untested) = match unit(setup, reps) {
        Ok(unit) => {
            let named: Vec<(&str, &[RobotResult])> = setup
                .conditions
                .iter()
                .zip(results)
                .map(|(c, batch)| (c.name.as_str(), batch.robots.as_slice()))
                .collect();
            (tests(setup, unit, &named), None)
        }
        Err(why) => (
            Vec::new(),
            (setup.conditions.len() > 1).then(|| why.to_owned()),
        ),
    };
    let summary = Summary {
        schema: 1,
        scenario: setup.name.clone(),
        seed: setup.seed,
        reps,
        conditions,
        tests,
        untested,
        points: Vec::new(),
        forked_from: None,
    };
    Report {
        summary,
        curves,
        robots: rows,
    }
}

/// Summarizes a sweep: every point (its parameters and setup) with its results. Without
/// parameters (no sweep) this is [`summarize`] of the one point.
pub fn summarize_points(
    points: &[(&[(String, AxisValue)], &Setup)],
    results: &[Vec<WorldResults>],
) -> Report {
    let empty = || Curves {
        names: Vec::new(),
        curves: Vec::new(),
    };
    let first = points.first().map(|&(_, s)| s);
    if let ([(parameters, setup)], [batches]) = (points, results)
        && parameters.is_empty()
    {
        return summarize(setup, setup.reps, batches);
    }
    let mut report = Report {
        summary: Summary {
            schema: 1,
            scenario: first.map(|s| s.name.clone()).unwrap_or_default(),
            seed: first.map_or(0, |s| s.seed),
            reps: first.map_or(0, |s| s.reps),
            conditions: Vec::new(),
            tests: Vec::new(),
            untested: None,
            points: Vec::new(),
            forked_from: None,
        },
        curves: empty(),
        robots: Vec::new(),
    };
    for (&(parameters, setup), batches) in points.iter().zip(results) {
        let point = summarize(setup, setup.reps, batches);
        let label: Vec<String> = parameters.iter().map(|(f, v)| format!("{f}={v}")).collect();
        let tag = |name: &str| format!("{name}[{}]", label.join(" "));
        report
            .curves
            .names
            .extend(point.curves.names.iter().map(|n| tag(n)));
        report.curves.curves.extend(point.curves.curves);
        report
            .robots
            .extend(point.robots.into_iter().map(|(n, rows)| (tag(&n), rows)));
        report.summary.points.push(PointSummary {
            parameters: Parameters(parameters.to_vec()),
            reps: setup.reps,
            conditions: point.summary.conditions,
            tests: point.summary.tests,
            untested: point.summary.untested,
        });
    }
    report
}
