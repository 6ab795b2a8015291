//! One LSTM cell step over the rows of a batch, forward and backward: the gates' activations,
//! the cell and hidden states, and their gradients. Element-wise, compiled for the widest
//! vectors the CPU has.

use super::activation::{sigmoid, tanh};

/// Runs `$body`, a call of an `#[inline(always)]` function, compiled for the widest vectors
/// the CPU has (AVX-512, AVX2; checked per call, a cached load) and for the baseline
/// otherwise. The operations are element-wise without fused multiply-adds, so every build
/// gives the same bits.
macro_rules! widest {
    ($body:expr) => {{
        #[cfg(target_arch = "x86_64")]
        {
            #[target_feature(enable = "avx512f")]
            fn avx512<R>(f: impl FnOnce() -> R) -> R {
                f()
            }
            #[target_feature(enable = "avx2")]
            fn avx2<R>(f: impl FnOnce() -> R) -> R {
                f()
            }
            if std::is_x86_feature_detected!("avx512f") {
                // SAFETY: AVX-512F was detected on this CPU just above.
                return unsafe { avx512(|| $body) };
            }
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: AVX2 was detected on this CPU just above.
                return unsafe { avx2(|| $body) };
            }
        }
        $body
    }};
}

/// One LSTM cell step for a batch: `gates` holds pre-activations on entry and activations
/// on exit (input, forget, cell, output blocks of `h` each per row).
pub(super) fn cell_forward(
    h: usize,
    gates: &mut [f32],
    c_prev: &[f32],
    c: &mut [f32],
    tc: &mut [f32],
    h_out: &mut [f32],
) {
    widest!(cell_forward_rows(h, gates, c_prev, c, tc, h_out))
}

#[inline(always)]
fn cell_forward_rows(
    h: usize,
    gates: &mut [f32],
    c_prev: &[f32],
    c: &mut [f32],
    tc: &mut [f32],
    h_out: &mut [f32],
) {
    let rows = gates
        .chunks_exact_mut(4 * h)
        .zip(c_prev.chunks_exact(h))
        .zip(c.chunks_exact_mut(h))
        .zip(tc.chunks_exact_mut(h))
        .zip(h_out.chunks_exact_mut(h));
    for ((((row, cp), c), tc), ho) in rows {
        let (input_forget, rest) = row.split_at_mut(2 * h);
        let (g, o) = rest.split_at_mut(h);
        for x in input_forget.iter_mut() {
            *x = sigmoid(*x);
        }
        for x in o.iter_mut() {
            *x = sigmoid(*x);
        }
        for x in g.iter_mut() {
            *x = tanh(*x);
        }
        let (i, f) = input_forget.split_at(h);
        for ((((c, &cp), &f), &i), &g) in c.iter_mut().zip(cp).zip(f).zip(i).zip(g.iter()) {
            *c = f * cp + i * g;
        }
        for (((tc, ho), &c), &o) in tc.iter_mut().zip(ho.iter_mut()).zip(c.iter()).zip(o.iter()) {
            *tc = tanh(c);
            *ho = o * *tc;
        }
    }
}

/// The cell's backward step for a batch: from the gradient at the hidden state `dh` and at
/// the cell state `dc` (replaced by the gradient at the previous cell state), the gradient at
/// the gates' pre-activations `da`.
pub(super) fn cell_backward(
    h: usize,
    gates: &[f32],
    tc: &[f32],
    c_prev: &[f32],
    dh: &[f32],
    dc: &mut [f32],
    da: &mut [f32],
) {
    widest!(cell_backward_rows(h, gates, tc, c_prev, dh, dc, da))
}

#[inline(always)]
fn cell_backward_rows(
    h: usize,
    gates: &[f32],
    tc: &[f32],
    c_prev: &[f32],
    dh: &[f32],
    dc: &mut [f32],
    da: &mut [f32],
) {
    for (b, (row, d)) in gates
        .chunks_exact(4 * h)
        .zip(da.chunks_exact_mut(4 * h))
        .enumerate()
    {
        let (i, rest) = row.split_at(h);
        let (f, rest) = rest.split_at(h);
        let (g, o) = rest.split_at(h);
        let (di, rest) = d.split_at_mut(h);
        let (df, rest) = rest.split_at_mut(h);
        let (dg, do_) = rest.split_at_mut(h);
        let span = b * h..(b + 1) * h;
        let (tc, cp, dh, dc) = (
            &tc[span.clone()],
            &c_prev[span.clone()],
            &dh[span.clone()],
            &mut dc[span],
        );
        for k in 0..h {
            let dck = dc[k] + dh[k] * o[k] * (1.0 - tc[k] * tc[k]);
            do_[k] = dh[k] * tc[k] * o[k] * (1.0 - o[k]);
            di[k] = dck * g[k] * i[k] * (1.0 - i[k]);
            df[k] = dck * cp[k] * f[k] * (1.0 - f[k]);
            dg[k] = dck * i[k] * (1.0 - g[k] * g[k]);
            dc[k] = dck * f[k];
        }
    }
}
