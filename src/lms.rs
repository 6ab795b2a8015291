//! A linear perceptron trained by the least-mean-squares rule (the paper's Eq. 1):
//! Δw_ij = ε V_i (y_j - ŷ_j), with ŷ_j = Σ_i w_ij V_i.

use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

/// Outputs are stored in lanes of this many, so that every update is a run of full lanes.
const LANES: usize = 8;

/// A single-layer linear network from `inputs` features to `outputs` scores.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lms {
    inputs: usize,
    outputs: usize,
    /// `outputs` rounded up to whole lanes; the padding outputs keep zero weights forever
    /// (their target is 0 and so is their prediction).
    stride: usize,
    /// Learning rate ε (unitless, > 0).
    rate: f32,
    /// Weights, input-major: `weights[i * stride + j]` links input i to output j, so that
    /// one input's contribution to every output is a contiguous run.
    weights: SmallVec<[f32; 96]>,
}

impl Lms {
    /// A network with all weights zero.
    pub fn new(inputs: usize, outputs: usize, rate: f32) -> Self {
        let stride = outputs.next_multiple_of(LANES);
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

    /// One LMS step towards a target that is 1 on the outputs in `hot` and 0 elsewhere.
    ///
    /// Works lane by lane so that the sums for different outputs proceed side by side.
    pub fn train_hot(&mut self, x: &[f32], hot: &[usize]) {
        let (inputs, stride) = (self.inputs, self.stride);
        let x = &x[..inputs];
        for start in (0..stride).step_by(LANES) {
            let lane = |w: &[f32], i: usize| -> [f32; LANES] {
                w[i * stride + start..][..LANES]
                    .try_into()
                    .expect("whole lanes")
            };
            let mut step = [0.0f32; LANES];
            for (i, &xi) in x.iter().enumerate() {
                let w = lane(&self.weights, i);
                for k in 0..LANES {
                    step[k] += w[k] * xi;
                }
            }
            for s in &mut step {
                *s *= -self.rate;
            }
            for &j in hot.iter().filter(|&&j| (start..start + LANES).contains(&j)) {
                step[j - start] += self.rate;
            }
            for (i, &xi) in x.iter().enumerate() {
                let w = &mut self.weights[i * stride + start..][..LANES];
                for k in 0..LANES {
                    w[k] += step[k] * xi;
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

#[cfg(test)]
mod tests {
    use super::*;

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
    fn one_step_follows_equation_one() {
        let mut net = Lms::new(2, 2, 0.5);
        net.train_one_hot(&[1.0, 2.0], 1);
        // ŷ = 0 before the step, so Δw_1i = 0.5 * V_i * 1 and output 0 is unchanged.
        assert_eq!(net.score(&[1.0, 0.0], 1), 0.5);
        assert_eq!(net.score(&[0.0, 1.0], 1), 1.0);
        assert_eq!(net.score(&[1.0, 1.0], 0), 0.0);
    }
}
