//! A sequence-to-sequence LSTM from a phrase's words to a joint-angle trajectory (the paper's
//! verb model): an encoder LSTM reads the words (one-hot, so a word's input weights are one
//! row), a decoder LSTM started from the encoder's state runs free for the trajectory's steps,
//! each step fed the joint angles it emitted last, and a linear read-out gives the angles.
//! Trained on mean-squared error with Adam.
//!
//! Pure code: no ECS. Training and inference write into a [`Pass`], scratch space reused from
//! call to call, so they allocate only when a batch is larger than any before.

mod activation;
mod cell;
mod gemm;
mod pass;

pub use pass::{Pass, SILENCE};

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// The model's sizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shape {
    /// Hidden units of both LSTMs.
    pub hidden: usize,
    /// Joint angles per trajectory step (the decoder's output width).
    pub joints: usize,
    /// Trajectory steps the decoder emits.
    pub steps: usize,
}

impl Shape {
    /// Floating-point operations of one training step (forward and backward) on one phrase of
    /// `words` words: the forward pass's matrix products, and two of the same size in the
    /// backward pass for each (a multiply-add counts 2; gates and Adam are left out).
    pub fn training_flops(&self, words: usize) -> u64 {
        let (h, j, t) = (self.hidden as u64, self.joints as u64, self.steps as u64);
        let encoder = words.saturating_sub(1) as u64 * 2 * h * 4 * h;
        let decoder = t * (2 * (j + h) * 4 * h + 2 * h * j);
        3 * (encoder + decoder)
    }

    /// Weights of everything but the words' input rows.
    fn core(&self) -> usize {
        let (h4, j) = (4 * self.hidden, self.joints);
        self.hidden * h4 + h4 + (j + self.hidden) * h4 + h4 + self.hidden * j + j
    }
}

/// Offsets of the parameter blocks in the flat weight vector; the words' rows come last so
/// that a new word appends.
#[derive(Clone, Copy, Debug)]
struct Layout {
    /// Encoder recurrent weights, hidden x 4 hidden.
    enc_h: usize,
    /// Encoder gate biases, 4 hidden.
    enc_b: usize,
    /// Decoder weights, (joints + hidden) x 4 hidden: input rows, then recurrent rows.
    dec_w: usize,
    /// Decoder gate biases, 4 hidden.
    dec_b: usize,
    /// Read-out weights, hidden x joints.
    out_w: usize,
    /// Read-out biases, joints.
    out_b: usize,
    /// Encoder input rows, one of 4 hidden per word.
    words: usize,
}

impl Layout {
    fn of(shape: &Shape) -> Self {
        let (h, h4, j) = (shape.hidden, 4 * shape.hidden, shape.joints);
        let enc_b = h * h4;
        let dec_w = enc_b + h4;
        let dec_b = dec_w + (j + h) * h4;
        let out_w = dec_b + h4;
        let out_b = out_w + h * j;
        Self {
            enc_h: 0,
            enc_b,
            dec_w,
            dec_b,
            out_w,
            out_b,
            words: out_b + j,
        }
    }
}

/// Adam's settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Adam {
    /// Step size.
    pub learning_rate: f32,
    /// Decay of the first-moment estimate, in [0, 1).
    pub beta1: f32,
    /// Decay of the second-moment estimate, in [0, 1).
    pub beta2: f32,
    /// Added to the root of the second moment.
    pub epsilon: f32,
    /// Largest global gradient norm; larger gradients are scaled down to it (0: no clipping).
    pub clip: f32,
}

impl Default for Adam {
    fn default() -> Self {
        Self {
            learning_rate: 0.005,
            beta1: 0.9,
            beta2: 0.999,
            epsilon: 1e-8,
            clip: 1.0,
        }
    }
}

/// The model: its weights and Adam's state, all serializable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Seq2Seq {
    shape: Shape,
    adam: Adam,
    /// Every parameter, in [`Layout`] order.
    weights: Vec<f32>,
    /// Adam's first-moment estimates, one per weight.
    first: Vec<f32>,
    /// Adam's second-moment estimates, one per weight.
    second: Vec<f32>,
    /// Adam steps taken.
    updates: u32,
}

impl Seq2Seq {
    /// A model with no words yet, weights uniform in +-1/sqrt(hidden) and forget-gate
    /// biases 1.
    pub fn new(shape: Shape, adam: Adam, rng: &mut impl Rng) -> Self {
        let bound = 1.0 / (shape.hidden as f32).sqrt();
        let mut weights: Vec<f32> = (0..shape.core())
            .map(|_| rng.random_range(-bound..bound))
            .collect();
        let layout = Layout::of(&shape);
        let h = shape.hidden;
        for bias in [layout.enc_b, layout.dec_b] {
            weights[bias + h..bias + 2 * h].fill(1.0);
        }
        let n = weights.len();
        Self {
            shape,
            adam,
            weights,
            first: vec![0.0; n],
            second: vec![0.0; n],
            updates: 0,
        }
    }

    /// The model's sizes.
    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// Words the encoder reads (its one-hot width).
    pub fn words(&self) -> usize {
        (self.weights.len() - self.shape.core()) / (4 * self.shape.hidden)
    }

    /// Number of parameters.
    pub fn parameters(&self) -> usize {
        self.weights.len()
    }

    /// Adam steps taken so far.
    pub fn updates(&self) -> u32 {
        self.updates
    }

    /// Grows the one-hot input by one word, its row drawn like the other weights; returns
    /// the word's input index.
    pub fn add_word(&mut self, rng: &mut impl Rng) -> u16 {
        let bound = 1.0 / (self.shape.hidden as f32).sqrt();
        let index = self.words() as u16;
        let row = 4 * self.shape.hidden;
        self.weights
            .extend((0..row).map(|_| rng.random_range(-bound..bound)));
        self.first.resize(self.weights.len(), 0.0);
        self.second.resize(self.weights.len(), 0.0);
        index
    }

    /// One Adam step on the batch loaded in `pass`; returns the batch's loss before the step
    /// (mean squared error per angle, rad^2).
    pub fn train(&mut self, pass: &mut Pass) -> f32 {
        let loss = pass.forward(self);
        pass.backward(self);
        self.apply(pass.gradients());
        loss
    }

    /// The loss on the batch loaded in `pass` (mean squared error per angle, rad^2).
    pub fn loss(&self, pass: &mut Pass) -> f32 {
        pass.forward(self)
    }

    /// Adam's update from `grads`, clipped to the configured global norm.
    fn apply(&mut self, grads: &[f32]) {
        let a = self.adam;
        let norm = grads.iter().map(|g| g * g).sum::<f32>().sqrt();
        let scale = if a.clip > 0.0 && norm > a.clip {
            a.clip / norm
        } else {
            1.0
        };
        self.updates += 1;
        let t = self.updates as i32;
        let step = a.learning_rate * (1.0 - a.beta2.powi(t)).sqrt() / (1.0 - a.beta1.powi(t));
        for (((w, m), v), &g) in self
            .weights
            .iter_mut()
            .zip(&mut self.first)
            .zip(&mut self.second)
            .zip(grads)
        {
            let g = g * scale;
            *m = a.beta1 * *m + (1.0 - a.beta1) * g;
            *v = a.beta2 * *v + (1.0 - a.beta2) * g * g;
            *w -= step * *m / (v.sqrt() + a.epsilon);
        }
    }
}

#[cfg(test)]
mod tests;
