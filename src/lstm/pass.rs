//! One forward and backward pass over a batch: the activations kept for back-propagation
//! through time, the gradients, and the scratch they need.
//!
//! Batches are laid out step-major: at each time step the batch's rows are contiguous, so
//! each step's gates for the whole batch are one matrix product.

use super::cell::{cell_backward, cell_forward};
use super::gemm::{View, gemm, transpose};
use super::{Layout, Seq2Seq, Shape};

/// No word at this encoder step: phrases shorter than the batch's longest start late.
const NONE: u32 = u32::MAX;

/// A silent encoder step: the cell runs on without a word.
const SILENT: u32 = u32::MAX - 1;

/// The input index that stands for a silent step in a loaded phrase.
pub const SILENCE: u16 = u16::MAX;

/// Scratch for training and running a [`Seq2Seq`] on a batch of phrases; reusable across
/// models of the same shape and batches of any size.
#[derive(Clone, Debug, Default)]
pub struct Pass {
    shape: Option<Shape>,
    /// Phrases in the batch.
    batch: usize,
    /// Encoder steps: the longest phrase's words.
    words: usize,
    /// Whether targets were loaded.
    targets_loaded: bool,
    /// Input index of each phrase's word per encoder step, words x batch, [`NONE`] before a
    /// short phrase starts.
    tokens: Vec<u32>,
    /// Target angles, steps x batch x joints.
    targets: Vec<f32>,
    /// Encoder gate activations (input, forget, cell, output), words x batch x 4 hidden.
    enc_gates: Vec<f32>,
    /// Encoder cell states, words x batch x hidden.
    enc_c: Vec<f32>,
    /// tanh of the encoder cell states.
    enc_tc: Vec<f32>,
    /// Encoder hidden states.
    enc_h: Vec<f32>,
    /// Decoder inputs (last angles, then last hidden state), steps x batch x (joints + hidden).
    dec_z: Vec<f32>,
    /// Decoder gate activations, steps x batch x 4 hidden.
    dec_gates: Vec<f32>,
    /// Decoder cell states, steps x batch x hidden.
    dec_c: Vec<f32>,
    /// tanh of the decoder cell states.
    dec_tc: Vec<f32>,
    /// Decoder hidden states.
    dec_h: Vec<f32>,
    /// Emitted angles, steps x batch x joints.
    y: Vec<f32>,
    /// Gradient of every weight, in the model's layout.
    grads: Vec<f32>,
    /// The recurrent and output weight matrices transposed, in the model's layout.
    transposed: Vec<f32>,
    /// Gradient at the gates' pre-activations, batch x 4 hidden.
    da: Vec<f32>,
    /// Gradient at a decoder step's inputs, batch x (joints + hidden).
    dz: Vec<f32>,
    /// Gradient at a hidden state, batch x hidden.
    dh: Vec<f32>,
    /// Gradient at a cell state, batch x hidden.
    dc: Vec<f32>,
    /// Gradient at the decoder's gate pre-activations, steps x batch x 4 hidden.
    dec_da: Vec<f32>,
    /// Gradient at the emitted angles, steps x batch x joints.
    dec_dy: Vec<f32>,
    /// A zero cell state, batch x hidden.
    zeros: Vec<f32>,
}

fn fit(v: &mut Vec<f32>, n: usize) {
    v.clear();
    v.resize(n, 0.0);
}

impl Pass {
    /// Empty scratch; it grows on first use.
    pub fn new() -> Self {
        Self::default()
    }

    /// Loads `batch` phrases (words as input indices, at least one each) and, where given,
    /// their target trajectories (steps x joints, row-major).
    pub fn load<'a>(
        &mut self,
        shape: Shape,
        batch: usize,
        mut sample: impl FnMut(usize) -> (&'a [u16], Option<&'a [f32]>),
    ) {
        let (h, j, t) = (shape.hidden, shape.joints, shape.steps);
        let words = (0..batch).map(|b| sample(b).0.len()).max().unwrap_or(0);
        self.shape = Some(shape);
        self.batch = batch;
        self.words = words;
        self.tokens.clear();
        self.tokens.resize(words * batch, NONE);
        fit(&mut self.targets, t * batch * j);
        self.targets_loaded = batch > 0;
        for b in 0..batch {
            let (phrase, target) = sample(b);
            let late = words - phrase.len();
            for (s, &w) in phrase.iter().enumerate() {
                self.tokens[(late + s) * batch + b] = match w {
                    SILENCE => SILENT,
                    w => u32::from(w),
                };
            }
            match target {
                Some(target) => {
                    for step in 0..t {
                        let row = &target[step * j..(step + 1) * j];
                        let at = (step * batch + b) * j;
                        self.targets[at..at + j].copy_from_slice(row);
                    }
                }
                None => self.targets_loaded = false,
            }
        }
        for (v, n) in [
            (&mut self.enc_gates, words * batch * 4 * h),
            (&mut self.enc_c, words * batch * h),
            (&mut self.enc_tc, words * batch * h),
            (&mut self.enc_h, words * batch * h),
            (&mut self.dec_z, t * batch * (j + h)),
            (&mut self.dec_gates, t * batch * 4 * h),
            (&mut self.dec_c, t * batch * h),
            (&mut self.dec_tc, t * batch * h),
            (&mut self.dec_h, t * batch * h),
            (&mut self.y, t * batch * j),
            (&mut self.da, batch * 4 * h),
            (&mut self.dz, batch * (j + h)),
            (&mut self.dh, batch * h),
            (&mut self.dc, batch * h),
            (&mut self.dec_da, t * batch * 4 * h),
            (&mut self.dec_dy, t * batch * j),
            (&mut self.zeros, batch * h),
        ] {
            fit(v, n);
        }
    }

    /// Phrases loaded.
    pub fn batch(&self) -> usize {
        self.batch
    }

    /// The trajectory generated for phrase `b` by the last forward pass, steps x joints,
    /// written into `out`.
    pub fn generated(&self, b: usize, out: &mut [f32]) {
        let shape = self.shape.expect("a batch is loaded");
        let j = shape.joints;
        for step in 0..shape.steps {
            let at = (step * self.batch + b) * j;
            out[step * j..(step + 1) * j].copy_from_slice(&self.y[at..at + j]);
        }
    }

    /// The gradients of the last backward pass, in the model's weight layout.
    pub fn gradients(&self) -> &[f32] {
        &self.grads
    }

    /// Runs `model` on the loaded batch; returns the mean squared error per angle against the
    /// targets (0 without targets).
    pub fn forward(&mut self, model: &Seq2Seq) -> f32 {
        let shape = model.shape;
        assert_eq!(self.shape, Some(shape), "batch loaded for another shape");
        let (bn, h, j, steps) = (self.batch, shape.hidden, shape.joints, shape.steps);
        if bn == 0 {
            return 0.0;
        }
        let (h4, zw) = (4 * h, j + h);
        let lay = Layout::of(&shape);
        let w = &model.weights;
        for s in 0..self.words {
            let span = s * bn * h..(s + 1) * bn * h;
            let gates = &mut self.enc_gates[s * bn * h4..(s + 1) * bn * h4];
            for (b, pre) in gates.chunks_exact_mut(h4).enumerate() {
                pre.copy_from_slice(&w[lay.enc_b..lay.enc_b + h4]);
                let token = self.tokens[s * bn + b];
                if token != NONE && token != SILENT {
                    let row = lay.words + token as usize * h4;
                    for (p, x) in pre.iter_mut().zip(&w[row..row + h4]) {
                        *p += x;
                    }
                }
            }
            if s > 0 {
                gemm(
                    bn,
                    h,
                    h4,
                    View::rows(&self.enc_h[(s - 1) * bn * h..s * bn * h], h),
                    &w[lay.enc_h..lay.enc_b],
                    true,
                    gates,
                );
            }
            let (before, now) = self.enc_c.split_at_mut(s * bn * h);
            let c_prev = if s > 0 {
                &before[(s - 1) * bn * h..]
            } else {
                &self.zeros[..]
            };
            cell_forward(
                h,
                gates,
                c_prev,
                &mut now[..bn * h],
                &mut self.enc_tc[span.clone()],
                &mut self.enc_h[span],
            );
            for b in 0..bn {
                if self.tokens[s * bn + b] == NONE {
                    let at = s * bn * h + b * h;
                    self.enc_c[at..at + h].fill(0.0);
                    self.enc_h[at..at + h].fill(0.0);
                }
            }
        }
        let last = self.words.saturating_sub(1);
        for t in 0..steps {
            let z = &mut self.dec_z[t * bn * zw..(t + 1) * bn * zw];
            for b in 0..bn {
                let row = &mut z[b * zw..(b + 1) * zw];
                if t == 0 {
                    row[..j].fill(0.0);
                    let at = last * bn * h + b * h;
                    row[j..].copy_from_slice(&self.enc_h[at..at + h]);
                } else {
                    let at = ((t - 1) * bn + b) * j;
                    row[..j].copy_from_slice(&self.y[at..at + j]);
                    let at = ((t - 1) * bn + b) * h;
                    row[j..].copy_from_slice(&self.dec_h[at..at + h]);
                }
            }
            let gates = &mut self.dec_gates[t * bn * h4..(t + 1) * bn * h4];
            for pre in gates.chunks_exact_mut(h4) {
                pre.copy_from_slice(&w[lay.dec_b..lay.dec_b + h4]);
            }
            gemm(
                bn,
                zw,
                h4,
                View::rows(z, zw),
                &w[lay.dec_w..lay.dec_b],
                true,
                gates,
            );
            let (before, now) = self.dec_c.split_at_mut(t * bn * h);
            let c_prev = if t == 0 {
                &self.enc_c[last * bn * h..(last + 1) * bn * h]
            } else {
                &before[(t - 1) * bn * h..]
            };
            let h_t = &mut self.dec_h[t * bn * h..(t + 1) * bn * h];
            cell_forward(
                h,
                gates,
                c_prev,
                &mut now[..bn * h],
                &mut self.dec_tc[t * bn * h..(t + 1) * bn * h],
                h_t,
            );
            let y_t = &mut self.y[t * bn * j..(t + 1) * bn * j];
            for row in y_t.chunks_exact_mut(j) {
                row.copy_from_slice(&w[lay.out_b..lay.out_b + j]);
            }
            gemm(
                bn,
                h,
                j,
                View::rows(h_t, h),
                &w[lay.out_w..lay.out_b],
                true,
                y_t,
            );
        }
        if !self.targets_loaded {
            return 0.0;
        }
        let sum: f32 = self
            .y
            .iter()
            .zip(&self.targets)
            .map(|(y, t)| (y - t) * (y - t))
            .sum();
        sum / self.y.len() as f32
    }

    /// Back-propagates the loss of the last [`forward`](Self::forward) through time, filling
    /// [`gradients`](Self::gradients).
    pub fn backward(&mut self, model: &Seq2Seq) {
        let shape = model.shape;
        assert!(self.targets_loaded, "backward needs targets");
        let (bn, h, j, steps) = (self.batch, shape.hidden, shape.joints, shape.steps);
        let (h4, zw) = (4 * h, j + h);
        let lay = Layout::of(&shape);
        let w = &model.weights;
        fit(&mut self.grads, w.len());
        fit(&mut self.transposed, w.len());
        for (span, cols) in [
            (lay.out_w..lay.out_b, j),
            (lay.dec_w..lay.dec_b, h4),
            (lay.enc_h..lay.enc_b, h4),
        ] {
            transpose(&w[span.clone()], cols, &mut self.transposed[span]);
        }
        let (g, wt) = (&mut self.grads, &self.transposed);
        let scale = 2.0 / self.y.len() as f32;
        self.dc.fill(0.0);
        let last = self.words.saturating_sub(1);
        // Back through the decoder's steps. The weight gradients are sums over steps of one
        // product each; they are left for one product over every step after the loop, which
        // is far faster than many thin ones.
        for t in (0..steps).rev() {
            let y_t = &self.y[t * bn * j..(t + 1) * bn * j];
            let target = &self.targets[t * bn * j..(t + 1) * bn * j];
            let dy = &mut self.dec_dy[t * bn * j..(t + 1) * bn * j];
            for (((dy, y), tg), b) in dy.iter_mut().zip(y_t).zip(target).zip(0..) {
                *dy = scale * (y - tg);
                if t + 1 < steps {
                    *dy += self.dz[(b / j) * zw + b % j];
                }
            }
            gemm(
                bn,
                j,
                h,
                View::rows(dy, j),
                &wt[lay.out_w..lay.out_b],
                false,
                &mut self.dh,
            );
            if t + 1 < steps {
                for b in 0..bn {
                    let from = &self.dz[b * zw + j..(b + 1) * zw];
                    for (d, x) in self.dh[b * h..(b + 1) * h].iter_mut().zip(from) {
                        *d += x;
                    }
                }
            }
            let c_prev = if t == 0 {
                &self.enc_c[last * bn * h..(last + 1) * bn * h]
            } else {
                &self.dec_c[(t - 1) * bn * h..t * bn * h]
            };
            let da = &mut self.dec_da[t * bn * h4..(t + 1) * bn * h4];
            cell_backward(
                h,
                &self.dec_gates[t * bn * h4..(t + 1) * bn * h4],
                &self.dec_tc[t * bn * h..(t + 1) * bn * h],
                c_prev,
                &self.dh,
                &mut self.dc,
                da,
            );
            gemm(
                bn,
                h4,
                zw,
                View::rows(da, h4),
                &wt[lay.dec_w..lay.dec_b],
                false,
                &mut self.dz,
            );
        }
        let (out_w, out_b) = g[lay.out_w..lay.out_b + j].split_at_mut(lay.out_b - lay.out_w);
        linear_gradients(&self.dec_h, h, &self.dec_dy, j, out_w, out_b);
        let (dec_w, dec_b) = g[lay.dec_w..lay.dec_b + h4].split_at_mut(lay.dec_b - lay.dec_w);
        linear_gradients(&self.dec_z, zw, &self.dec_da, h4, dec_w, dec_b);
        for b in 0..bn {
            let from = &self.dz[b * zw + j..(b + 1) * zw];
            self.dh[b * h..(b + 1) * h].copy_from_slice(from);
        }
        for s in (0..self.words).rev() {
            let c_prev = if s > 0 {
                &self.enc_c[(s - 1) * bn * h..s * bn * h]
            } else {
                &self.zeros[..]
            };
            cell_backward(
                h,
                &self.enc_gates[s * bn * h4..(s + 1) * bn * h4],
                &self.enc_tc[s * bn * h..(s + 1) * bn * h],
                c_prev,
                &self.dh,
                &mut self.dc,
                &mut self.da,
            );
            for b in 0..bn {
                let da = &mut self.da[b * h4..(b + 1) * h4];
                match self.tokens[s * bn + b] {
                    NONE => da.fill(0.0),
                    SILENT => {}
                    token => {
                        let row = lay.words + token as usize * h4;
                        for (gw, d) in g[row..row + h4].iter_mut().zip(da.iter()) {
                            *gw += d;
                        }
                    }
                }
            }
            add_rows(&mut g[lay.enc_b..lay.enc_b + h4], &self.da);
            if s > 0 {
                let h_prev = &self.enc_h[(s - 1) * bn * h..s * bn * h];
                gemm(
                    h,
                    bn,
                    h4,
                    View::transposed(h_prev, h),
                    &self.da,
                    true,
                    &mut g[lay.enc_h..lay.enc_b],
                );
                gemm(
                    bn,
                    h4,
                    h,
                    View::rows(&self.da, h4),
                    &wt[lay.enc_h..lay.enc_b],
                    false,
                    &mut self.dh,
                );
            }
        }
    }
}

/// Accumulates the gradients of a linear map `y = x w + b` over all its rows: `x` (rows x
/// `x_cols`) the inputs, `dy` (rows x `y_cols`) the gradient at the outputs.
fn linear_gradients(
    x: &[f32],
    x_cols: usize,
    dy: &[f32],
    y_cols: usize,
    w: &mut [f32],
    b: &mut [f32],
) {
    let rows = dy.len() / y_cols;
    gemm(
        x_cols,
        rows,
        y_cols,
        View::transposed(x, x_cols),
        dy,
        true,
        w,
    );
    add_rows(b, dy);
}

/// Adds every row of `rows` (each as wide as `acc`) into `acc`.
fn add_rows(acc: &mut [f32], rows: &[f32]) {
    for row in rows.chunks_exact(acc.len()) {
        for (a, x) in acc.iter_mut().zip(row) {
            *a += x;
        }
    }
}
