//! Population measures of a condition: how the robots' curves, vocabularies, convergence
//! times and waits spread, and how loaded the caregivers are.

use super::summary::{OrderedMap, round};
use crate::experiment::{RobotResult, WorldResults};
use crate::lexicon::WordKind;
use crate::scenario::Setup;
use crate::stats::{convergence, mean_sd, moving_average};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Bins of the per-iteration histograms the reward quantiles are read from: quantiles are
/// exact to 1/BINS of the reward range.
const BINS: usize = 200;

/// Mean, sample sd and range of a quantity over robots.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Moments {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Moments {
    fn of(values: &[f64]) -> Self {
        let (mean, sd) = mean_sd(values);
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let finite = |x: f64| if x.is_finite() { round(x, 6) } else { 0.0 };
        Self {
            mean: round(mean, 6),
            sd: round(sd, 6),
            min: finite(min),
            max: finite(max),
        }
    }
}

/// The 10th, 50th and 90th percentiles over robots of their moving-average reward, per
/// iteration (read from histograms of 200 bins over the reward range).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quantiles {
    /// 10th percentile per iteration.
    pub p10: Vec<f64>,
    /// Median per iteration.
    pub p50: Vec<f64>,
    /// 90th percentile per iteration.
    pub p90: Vec<f64>,
}

/// How the robots' own convergence times spread in one phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseSpread {
    /// First iteration of the phase.
    pub phase_start: u32,
    /// Last iteration of the phase.
    pub phase_end: u32,
    /// Share of robots whose own curve converges in the phase (0..=1).
    pub converged: f64,
    /// Convergence times of those robots (null when none converges).
    pub iteration: Option<Moments>,
    /// Robots converging in each bin of `CONVERGENCE_BIN` (10) iterations from `phase_start`
    /// (the last bin may be shorter).
    pub histogram: Vec<u64>,
}

/// Iterations per bin of a phase's convergence histogram.
pub const CONVERGENCE_BIN: u32 = 10;

/// How loaded the caregivers are.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaregiverLoad {
    /// Caregivers over all repetitions.
    pub caregivers: usize,
    /// Requests answered per caregiver and step, on average.
    pub requests_per_step: f64,
    /// Most requests a caregiver answered in one step.
    pub peak: u32,
    /// Share of the objects handed over from memory for a heard word whose meaning there
    /// failed the robot (0..=1; 0 when none was): how often the caregiver was misled, by
    /// another robot's meaning of the word or by this robot's change of mind.
    pub misled: f64,
}

/// Population measures of one condition (every robot of every repetition).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PopulationSummary {
    /// Robots measured.
    pub robots: usize,
    /// Spread of the moving-average reward per iteration.
    pub reward_quantiles: Quantiles,
    /// How many robots end with each vocabulary size (grounded words).
    pub vocabulary_histogram: OrderedMap,
    /// Share of robots that know each grounded word.
    pub word_share: OrderedMap,
    /// Spread of the robots' own convergence times, per phase.
    pub convergence: Vec<PhaseSpread>,
    /// Steps robots spent waiting for a busy caregiver.
    pub waits: Moments,
    /// The caregivers' load.
    pub caregiver_load: CaregiverLoad,
}

/// One robot's line of `robots.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotRow {
    /// Repetition.
    pub rep: u32,
    /// Robot within the repetition.
    pub robot: u32,
    /// Grounded nouns.
    pub nouns: u32,
    /// Grounded verbs.
    pub verbs: u32,
    /// Steps waited.
    pub waits: u32,
    /// Mean reward over the run.
    pub mean_reward: f64,
    /// Its own convergence time per phase.
    pub convergence: Vec<Option<usize>>,
    /// Its grounded words.
    pub words: Vec<String>,
}

/// The moving-average curves of a condition, summarised in one pass over its robots.
pub struct CurvePass {
    /// (mean, sd) over robots per iteration.
    pub mean_sd: Vec<(f64, f64)>,
    /// Percentiles per iteration.
    pub quantiles: Quantiles,
    /// Per robot, its own convergence time per phase.
    pub convergence: Vec<Vec<Option<usize>>>,
}

/// Robots per chunk of the curve pass; chunks are walked in parallel.
const CHUNK: usize = 512;

/// Chunks walked side by side before their sums are added up, so that only this many
/// chunks' curves are held at once.
const WAVE: usize = 32;

/// One chunk of robots walked: their moving averages (each robot's `iterations` values or
/// fewer, one after another), their reward histograms added up, and their convergence times.
struct Walked {
    curves: Vec<f64>,
    lengths: Vec<usize>,
    histogram: Vec<u32>,
    own: Vec<Vec<Option<usize>>>,
}

/// Walks every robot's moving-average curve once: its moments, histograms and convergence.
/// Chunks of robots are walked in parallel; their sums are then added in robot order, so the
/// result does not depend on the thread count.
pub fn curves(setup: &Setup, robots: &[RobotResult], phases: &[(u32, u32)]) -> CurvePass {
    let iterations = setup.iterations as usize;
    let (lo, hi) = setup.reward_range();
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let bin = |v: f64| (((v - lo) / span * BINS as f64) as usize).min(BINS - 1);
    let walk = |chunk: &[RobotResult]| {
        let mut walked = Walked {
            curves: Vec::with_capacity(chunk.len() * iterations),
            lengths: Vec::with_capacity(chunk.len()),
            histogram: vec![0u32; iterations * BINS],
            own: Vec::with_capacity(chunk.len()),
        };
        let (mut rewards, mut ma) = (
            Vec::with_capacity(iterations),
            Vec::with_capacity(iterations),
        );
        for r in chunk {
            rewards.clear();
            let params = setup.robot_of(r.id.index);
            rewards.extend(r.steps.iter().map(|s| s.reward(params)));
            moving_average(&rewards, setup.window as usize, &mut ma);
            let curve = &ma[..ma.len().min(iterations)];
            for (i, &v) in curve.iter().enumerate() {
                walked.histogram[i * BINS + bin(v)] += 1;
            }
            walked.curves.extend_from_slice(curve);
            walked.lengths.push(curve.len());
            walked.own.push(
                phases
                    .iter()
                    .map(|&(a, b)| convergence(&ma, a as usize, b as usize))
                    .collect(),
            );
        }
        walked
    };
    let (mut sum, mut sum2) = (vec![0.0f64; iterations], vec![0.0f64; iterations]);
    let mut histogram = vec![0u32; iterations * BINS];
    let mut own = Vec::with_capacity(robots.len());
    let chunks: Vec<&[RobotResult]> = robots.chunks(CHUNK).collect();
    for wave in chunks.chunks(WAVE) {
        let walked: Vec<Walked> = wave.par_iter().map(|chunk| walk(chunk)).collect();
        for w in walked {
            let mut curves = w.curves.as_slice();
            for &len in &w.lengths {
                let (curve, rest) = curves.split_at(len);
                for (i, &v) in curve.iter().enumerate() {
                    sum[i] += v;
                    sum2[i] += v * v;
                }
                curves = rest;
            }
            for (total, c) in histogram.iter_mut().zip(&w.histogram) {
                *total += c;
            }
            own.extend(w.own);
        }
    }
    let n = robots.len().max(1) as f64;
    let mean_sd = sum
        .iter()
        .zip(&sum2)
        .map(|(&s, &s2)| {
            let mean = s / n;
            let var = if n > 1.0 {
                ((s2 - n * mean * mean) / (n - 1.0)).max(0.0)
            } else {
                0.0
            };
            (round(mean, 6), round(var.sqrt(), 6))
        })
        .collect();
    let quantile = |q: f64| -> Vec<f64> {
        histogram
            .chunks_exact(BINS)
            .map(|bins| {
                let target = (q * robots.len() as f64).ceil().max(1.0) as u64;
                let mut seen = 0u64;
                let k = bins.iter().position(|&c| {
                    seen += u64::from(c);
                    seen >= target
                });
                let k = k.unwrap_or(BINS - 1) as f64;
                round(lo + (k + 0.5) / BINS as f64 * (hi - lo), 4)
            })
            .collect()
    };
    CurvePass {
        mean_sd,
        quantiles: Quantiles {
            p10: quantile(0.1),
            p50: quantile(0.5),
            p90: quantile(0.9),
        },
        convergence: own,
    }
}

/// The population summary of one condition, and its robots' rows for `robots.csv`.
pub fn population(
    setup: &Setup,
    batch: &WorldResults,
    phases: &[(u32, u32)],
    pass: &CurvePass,
) -> (PopulationSummary, Vec<RobotRow>) {
    let robots = &batch.robots;
    let n = robots.len();
    let mut sizes = std::collections::BTreeMap::<u32, u64>::new();
    let mut knowers = vec![0u64; setup.dictionary.len()];
    for r in robots {
        *sizes.entry(r.nouns + r.verbs).or_default() += 1;
        for &w in &r.words {
            knowers[usize::from(w)] += 1;
        }
    }
    let share = |count: u64| round(count as f64 / n.max(1) as f64, 6);
    let word_share = (0..setup.dictionary.len())
        .filter(|&w| {
            matches!(
                setup.dictionary.kind(w as u16),
                WordKind::Noun(_) | WordKind::Verb(_)
            )
        })
        .map(|w| {
            (
                setup.dictionary.text(w as u16).to_owned(),
                share(knowers[w]),
            )
        })
        .collect();
    let convergence = phases
        .iter()
        .enumerate()
        .map(|(k, &(start, end))| {
            let times: Vec<f64> = pass
                .convergence
                .iter()
                .filter_map(|c| c[k])
                .map(|t| t as f64)
                .collect();
            let mut histogram = vec![0; (end - start) as usize / CONVERGENCE_BIN as usize + 1];
            for &t in &times {
                histogram[(t as usize - start as usize) / CONVERGENCE_BIN as usize] += 1;
            }
            PhaseSpread {
                phase_start: start,
                phase_end: end,
                converged: share(times.len() as u64),
                iteration: (!times.is_empty()).then(|| Moments::of(&times)),
                histogram,
            }
        })
        .collect();
    let waits: Vec<f64> = robots.iter().map(|r| f64::from(r.waits)).collect();
    let steps: u64 = batch.caregivers.iter().map(|c| u64::from(c.steps)).sum();
    let served: u64 = batch.caregivers.iter().map(|c| c.served).sum();
    let from_memory: u64 = batch.caregivers.iter().map(|c| c.from_memory).sum();
    let misled: u64 = batch.caregivers.iter().map(|c| c.misled).sum();
    let summary = PopulationSummary {
        robots: n,
        reward_quantiles: pass.quantiles.clone(),
        vocabulary_histogram: OrderedMap(
            sizes
                .into_iter()
                .map(|(k, v)| (k.to_string(), v as f64))
                .collect(),
        ),
        word_share: OrderedMap(word_share),
        convergence,
        waits: Moments::of(&waits),
        caregiver_load: CaregiverLoad {
            caregivers: batch.caregivers.len(),
            requests_per_step: round(served as f64 / steps.max(1) as f64, 6),
            peak: batch.caregivers.iter().map(|c| c.peak).max().unwrap_or(0),
            misled: round(misled as f64 / from_memory.max(1) as f64, 6),
        },
    };
    let rows = robots
        .iter()
        .zip(&pass.convergence)
        .map(|(r, own)| RobotRow {
            rep: r.id.rep,
            robot: r.id.index,
            nouns: r.nouns,
            verbs: r.verbs,
            waits: r.waits,
            mean_reward: round(
                r.steps
                    .iter()
                    .map(|s| f64::from(s.reward(setup.robot_of(r.id.index))))
                    .sum::<f64>()
                    / r.steps.len().max(1) as f64,
                6,
            ),
            convergence: own.clone(),
            words: r
                .words
                .iter()
                .map(|&w| setup.dictionary.text(w).to_owned())
                .collect(),
        })
        .collect();
    (summary, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{RobotId, Step};
    use std::path::Path;

    /// `robots` robots whose rewards follow a fixed pseudo-random pattern, some cut short.
    fn robots(count: u32, iterations: usize) -> Vec<RobotResult> {
        (0..count)
            .map(|index| RobotResult {
                steps: (0..iterations - (index as usize % 7))
                    .map(|i| {
                        let satisfied = (i * 31 + index as usize * 17) % 5 < 2 + i * 3 / iterations;
                        Step::new((i % 3) as u8, satisfied)
                    })
                    .collect(),
                ..RobotResult::blank(RobotId { rep: 0, index })
            })
            .collect()
    }

    #[test]
    fn the_curve_pass_matches_one_robot_after_another_whatever_the_threads() {
        let setup = crate::scenario::load(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper_control.ron"),
        )
        .unwrap();
        let iterations = setup.iterations as usize;
        // More robots than one wave of chunks, and a last chunk that is not full.
        let robots = robots((CHUNK * WAVE + CHUNK / 2 + 3) as u32, iterations);
        let phases = [
            (1, setup.iterations / 2),
            (setup.iterations / 2 + 1, setup.iterations),
        ];
        let on = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| curves(&setup, &robots, &phases))
        };
        let (one, two) = (on(1), on(2));
        assert_eq!(one.mean_sd, two.mean_sd);
        assert_eq!(one.convergence, two.convergence);
        assert_eq!(
            (&one.quantiles.p10, &one.quantiles.p50, &one.quantiles.p90),
            (&two.quantiles.p10, &two.quantiles.p50, &two.quantiles.p90)
        );
        // The same sums, robot after robot.
        let (mut sum, mut sum2, mut count) = (vec![0.0; iterations], vec![0.0; iterations], 0);
        let mut ma = Vec::new();
        for (r, own) in robots.iter().zip(&one.convergence) {
            let rewards: Vec<f32> = r
                .steps
                .iter()
                .map(|s| s.reward(setup.robot_of(r.id.index)))
                .collect();
            moving_average(&rewards, setup.window as usize, &mut ma);
            for (i, &v) in ma.iter().enumerate() {
                sum[i] += v;
                sum2[i] += v * v;
            }
            let expected: Vec<Option<usize>> = phases
                .iter()
                .map(|&(a, b)| convergence(&ma, a as usize, b as usize))
                .collect();
            assert_eq!(own, &expected);
            count += 1;
        }
        let n = f64::from(count);
        let mean = round(sum[iterations / 2] / n, 6);
        assert_eq!(one.mean_sd[iterations / 2].0, mean);
        let var = (sum2[9] - n * (sum[9] / n).powi(2)) / (n - 1.0);
        assert_eq!(one.mean_sd[9].1, round(var.sqrt(), 6));
    }
}
