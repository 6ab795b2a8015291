//! A linear perceptron trained by the least-mean-squares rule (the paper's Eq. 1):
//! Δw_ij = ε V_i (y_j - ŷ_j), with ŷ_j = Σ_i w_ij V_i.

use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

/// A [`Batch`] scores this many samples at once.
pub const LANES: usize = 8;

/// Outputs are stored in runs of this many (the width of SSE's vectors, the narrowest on
/// x86_64), so that every update is a run of whole vectors.
const RUN: usize = 4;

/// An update works on at most this many runs at once (16 outputs: four SSE registers of sums).
const GROUP: usize = 4;

/// A single-layer linear network from `inputs` features to `outputs` scores, with room for
/// `N` weights inline (more are stored on the heap).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lms<const N: usize> {
    inputs: usize,
    outputs: usize,
    /// `outputs` rounded up to whole runs of [`RUN`]; the padding outputs keep zero weights
    /// forever (their target is 0 and so is their prediction).
    stride: usize,
    /// Learning rate ε (unitless, > 0).
    rate: f32,
    /// Weights, input-major: `weights[i * stride + j]` links input i to output j, so that
    /// one input's contribution to every output is a contiguous run.
    #[serde(with = "crate::packed")]
    weights: SmallVec<[f32; N]>,
}

impl<const N: usize> Lms<N> {
    /// A network with all weights zero.
    pub fn new(inputs: usize, outputs: usize, rate: f32) -> Self {
        let stride = outputs.next_multiple_of(RUN);
        Self {
            inputs,
            outputs,
            stride,
            rate,
            weights: smallvec::smallvec![0.0; inputs * stride],
        }
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// The predicted score ŷ_j of output `j` for features `x`.
    pub fn score(&self, x: &[f32], j: usize) -> f32 {
        x.iter()
            .take(self.inputs)
            .enumerate()
            .map(|(i, x)| self.weights[i * self.stride + j] * x)
            .sum()
    }

    /// The scores ŷ_j of output `j` for block `block` of `batch`: sample `block * LANES + k`
    /// in lane k (0 past the last sample); each equal to [`Lms::score`] of that sample.
    pub fn scores(&self, batch: &Batch, block: usize, j: usize) -> [f32; LANES] {
        let lanes = &batch.lanes[block * batch.inputs..][..batch.inputs];
        let mut scores = [-0.0f32; LANES];
        for (x, row) in lanes.iter().zip(self.weights.chunks_exact(self.stride)) {
            let w = row[j];
            for (s, x) in scores.iter_mut().zip(x) {
                *s += w * x;
            }
        }
        scores
    }

    /// One LMS step towards a target that is 1 on the outputs in `hot` (distinct) and 0
    /// elsewhere.
    ///
    /// Works on up to four runs of outputs at once, a number known at compile time, so that
    /// their sums stay in registers while the inputs are walked.
    pub fn train_hot(&mut self, x: &[f32], hot: &[usize]) {
        let runs = self.stride / RUN;
        let mut first = 0;
        while runs - first >= GROUP {
            self.train_runs::<GROUP>(x, hot, first);
            first += GROUP;
        }
        match runs - first {
            0 => {}
            1 => self.train_runs::<1>(x, hot, first),
            2 => self.train_runs::<2>(x, hot, first),
            _ => self.train_runs::<3>(x, hot, first),
        }
    }

    /// [`Lms::train_hot`] on the `R` runs of outputs from run `first` on: each output's
    /// prediction summed over the inputs in order, then its step, then its weights.
    #[inline(always)]
    fn train_runs<const R: usize>(&mut self, x: &[f32], hot: &[usize], first: usize) {
        let (inputs, stride, rate) = (self.inputs, self.stride, self.rate);
        let x = &x[..inputs];
        let weights = &mut self.weights[..inputs * stride];
        let runs = |row: &[f32]| -> [[f32; RUN]; R] {
            *(row.as_chunks::<RUN>().0[first..].first_chunk::<R>())
                .expect("R runs from `first` lie within the stride")
        };
        let mut step = [[0.0f32; RUN]; R];
        for (row, &xi) in weights.chunks_exact(stride).zip(x) {
            let w = runs(row);
            for r in 0..R {
                for k in 0..RUN {
                    step[r][k] += w[r][k] * xi;
                }
            }
        }
        for s in step.as_flattened_mut() {
            *s *= -rate;
        }
        for &j in hot {
            if let Some(s) = (j / RUN).checked_sub(first).and_then(|r| step.get_mut(r)) {
                s[j % RUN] += rate;
            }
        }
        for (row, &xi) in weights.chunks_exact_mut(stride).zip(x) {
            let w = (row.as_chunks_mut::<RUN>().0[first..].first_chunk_mut::<R>())
                .expect("R runs from `first` lie within the stride");
            for r in 0..R {
                for k in 0..RUN {
                    w[r][k] += step[r][k] * xi;
                }
            }
        }
    }

    /// One LMS step towards a one-hot target: output `hot` should be 1, every other 0.
    pub fn train_one_hot(&mut self, x: &[f32], hot: usize) {
        self.train_hot(x, &[hot]);
    }

    /// The output with the highest score for `x` (first on ties), `None` without outputs.
    pub fn best(&self, x: &[f32]) -> Option<usize> {
        (0..self.outputs)
            .map(|j| (j, self.score(x, j)))
            .fold(None, |best, (j, s)| match best {
                Some((_, b)) if b >= s => best,
                _ => Some((j, s)),
            })
            .map(|(j, _)| j)
    }
}

/// Many samples' inputs, input-major in blocks of [`LANES`] samples, so that one output's
/// weights score a whole block at once ([`Lms::scores`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Batch {
    samples: usize,
    inputs: usize,
    /// `lanes[block * inputs + i][k]` is input i of sample `block * LANES + k`, 0 past the
    /// last sample.
    lanes: Vec<[f32; LANES]>,
}

impl Batch {
    /// The batch of `samples`, each cut or padded with 0 to `inputs` values.
    pub fn new<'a>(inputs: usize, samples: impl IntoIterator<Item = &'a [f32]>) -> Self {
        let mut batch = Self {
            samples: 0,
            inputs,
            lanes: Vec::new(),
        };
        for sample in samples {
            let (block, k) = (batch.samples / LANES, batch.samples % LANES);
            if k == 0 {
                batch.lanes.resize((block + 1) * inputs, [0.0; LANES]);
            }
            for (lane, &x) in batch.lanes[block * inputs..].iter_mut().zip(sample) {
                lane[k] = x;
            }
            batch.samples += 1;
        }
        batch
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Number of blocks of [`LANES`] samples.
    pub fn blocks(&self) -> usize {
        self.samples.div_ceil(LANES)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Lms = super::Lms<16>;

    #[test]
    fn learns_a_linearly_separable_set() {
        // Four objects, three classes, features with a constant bias input.
        let samples = [
            ([1.0, 0.9, 0.1, 0.0], 0),
            ([1.0, 0.8, 0.2, 0.1], 0),
            ([1.0, 0.1, 0.9, 0.0], 1),
            ([1.0, 0.0, 0.1, 0.9], 2),
        ];
        let mut net = Lms::new(4, 3, 0.2);
        for _ in 0..300 {
            for (x, y) in &samples {
                net.train_one_hot(x, *y);
            }
        }
        for (x, y) in &samples {
            assert_eq!(net.best(x), Some(*y));
            assert!(
                (net.score(x, *y) - 1.0).abs() < 0.25,
                "score {}",
                net.score(x, *y)
            );
        }
    }

    #[test]
    fn a_two_hot_target_raises_both_outputs() {
        let mut net = Lms::new(2, 3, 0.3);
        for _ in 0..200 {
            net.train_hot(&[1.0, 0.5], &[0, 2]);
        }
        let x = [1.0, 0.5];
        assert!((net.score(&x, 0) - 1.0).abs() < 1e-3 && (net.score(&x, 2) - 1.0).abs() < 1e-3);
        assert!(net.score(&x, 1).abs() < 1e-3);
    }

    #[test]
    fn a_batch_scores_each_sample_as_score_does() {
        let mut net = Lms::new(3, 2, 0.3);
        let samples: Vec<[f32; 3]> = (0..11)
            .map(|i| [1.0, i as f32 * 0.1, 1.0 - i as f32 * 0.07])
            .collect();
        for (i, x) in samples.iter().enumerate() {
            net.train_one_hot(x, i % 2);
        }
        let batch = Batch::new(3, samples.iter().map(|x| &x[..]));
        assert_eq!((batch.samples(), batch.blocks()), (11, 2));
        for j in 0..2 {
            for block in 0..batch.blocks() {
                let scores = net.scores(&batch, block, j);
                for (k, &s) in scores.iter().enumerate() {
                    match samples.get(block * LANES + k) {
                        Some(x) => assert_eq!(s.to_bits(), net.score(x, j).to_bits()),
                        None => assert_eq!(s, 0.0, "past the last sample"),
                    }
                }
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn batch_scores_match_single_scores(
            inputs in 1usize..9,
            outputs in 1usize..20,
            steps in proptest::collection::vec((0usize..40, 0usize..20), 0..30),
            features in proptest::collection::vec(-1.0f32..1.0, 9 * 40),
            samples in 1usize..40,
        ) {
            let rows: Vec<&[f32]> = features.chunks_exact(9).take(samples).collect();
            let mut net = Lms::new(inputs, outputs, 0.2);
            for &(sample, hot) in &steps {
                net.train_one_hot(rows[sample % samples], hot % outputs);
            }
            let batch = Batch::new(inputs, rows.iter().copied());
            for j in 0..outputs {
                for (i, x) in rows.iter().enumerate() {
                    let lane = net.scores(&batch, i / LANES, j)[i % LANES];
                    proptest::prop_assert_eq!(lane.to_bits(), net.score(x, j).to_bits());
                }
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn train_hot_is_equation_one(
            inputs in 1usize..10,
            outputs in 1usize..20,
            rate in 0.01f32..0.15,
            steps in proptest::collection::vec(
                (proptest::collection::vec(-1.0f32..1.0, 10), proptest::collection::btree_set(0usize..20, 0..3)),
                1..20,
            ),
        ) {
            // Eq. 1 as the paper writes it: ŷ_j = Σ_i w_ij V_i, then Δw_ij = ε V_i (y_j - ŷ_j).
            // The rate keeps ε |V|² < 2, where the rule converges.
            let mut naive = vec![vec![0.0f32; outputs]; inputs];
            let mut net = Lms::new(inputs, outputs, rate);
            for (x, hot) in &steps {
                let hot: std::collections::BTreeSet<usize> = hot.iter().map(|&j| j % outputs).collect();
                let hot: Vec<usize> = hot.into_iter().collect();
                let x = &x[..inputs];
                let predicted: Vec<f32> = (0..outputs)
                    .map(|j| (0..inputs).map(|i| naive[i][j] * x[i]).sum())
                    .collect();
                for (i, row) in naive.iter_mut().enumerate() {
                    for (j, w) in row.iter_mut().enumerate() {
                        let y = if hot.contains(&j) { 1.0 } else { 0.0 };
                        *w += rate * x[i] * (y - predicted[j]);
                    }
                }
                net.train_hot(x, &hot);
            }
            for (i, row) in naive.iter().enumerate() {
                let mut unit = vec![0.0f32; inputs];
                unit[i] = 1.0;
                for (j, &w) in row.iter().enumerate() {
                    // The same sums, rounded in another order: equal to a few ulps.
                    let tolerance = 1e-4 * (1.0 + w.abs());
                    proptest::prop_assert!((net.score(&unit, j) - w).abs() <= tolerance,
                        "w[{}][{}]: {} against {}", i, j, net.score(&unit, j), w);
                }
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn train_hot_matches_the_plain_rule_bit_for_bit(
            inputs in 1usize..8,
            outputs in 1usize..40,
            steps in proptest::collection::vec(
                (
                    proptest::collection::vec(-1.0f32..1.0, 8),
                    proptest::collection::btree_set(0usize..40, 0..3),
                ),
                1..12,
            ),
        ) {
            // Each output on its own, as the rule was written before outputs were grouped:
            // its prediction summed over the inputs in order, its step, then its weights.
            let mut net = Lms::new(inputs, outputs, 0.1);
            let mut plain = net.weights.to_vec();
            let stride = net.stride;
            for (x, hot) in &steps {
                let hot: std::collections::BTreeSet<usize> = hot.iter().map(|&j| j % outputs).collect();
                let hot: Vec<usize> = hot.into_iter().collect();
                for j in 0..stride {
                    let mut step = 0.0f32;
                    for i in 0..inputs {
                        step += plain[i * stride + j] * x[i];
                    }
                    step *= -0.1;
                    if hot.contains(&j) {
                        step += 0.1;
                    }
                    for i in 0..inputs {
                        plain[i * stride + j] += step * x[i];
                    }
                }
                net.train_hot(x, &hot);
            }
            let bits = |w: &[f32]| w.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            proptest::prop_assert_eq!(bits(&net.weights), bits(&plain));
        }
    }

    #[test]
    fn one_step_follows_equation_one() {
        let mut net = Lms::new(2, 2, 0.5);
        net.train_one_hot(&[1.0, 2.0], 1);
        // ŷ = 0 before the step, so Δw_1i = 0.5 * V_i * 1 and output 0 is unchanged.
        assert_eq!(net.score(&[1.0, 0.0], 1), 0.5);
        assert_eq!(net.score(&[0.0, 1.0], 1), 1.0);
        assert_eq!(net.score(&[1.0, 1.0], 0), 0.0);
    }
}
