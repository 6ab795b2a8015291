//! Small single-precision matrix products, written for the LSTM's shapes.
//!
//! The operands here are a few kilobytes (a batch of a dozen rows against a 40 x 128 gate
//! matrix), and a general library packs both operands into its own layout on every call,
//! which costs more than the product itself at this size. This kernel reads the right-hand
//! operand in place, row-major, and keeps a block of the result in registers while it runs
//! down the shared dimension, so the weights stay in the L1 cache across a batch's steps.
//!
//! Every result element is one chain of multiply-adds in the order of the shared dimension,
//! whatever the block sizes, so the AVX-512 and AVX2 builds give the same bits; the build for
//! CPUs without fused multiply-add rounds each product separately.

/// A left-hand operand: its data with row and column strides (elements).
#[derive(Clone, Copy)]
pub(crate) struct View<'a> {
    data: &'a [f32],
    rows: usize,
    cols: usize,
}

impl<'a> View<'a> {
    /// A row-major matrix with `cols` columns.
    pub fn rows(data: &'a [f32], cols: usize) -> Self {
        Self {
            data,
            rows: cols,
            cols: 1,
        }
    }

    /// The transpose of a row-major matrix with `cols` columns.
    pub fn transposed(data: &'a [f32], cols: usize) -> Self {
        Self {
            data,
            rows: 1,
            cols,
        }
    }

    fn holds(&self, m: usize, n: usize) -> bool {
        m == 0 || n == 0 || (m - 1) * self.rows + (n - 1) * self.cols < self.data.len()
    }

    #[inline(always)]
    fn at(&self, i: usize, p: usize) -> f32 {
        self.data[i * self.rows + p * self.cols]
    }
}

/// `c` (m x n, row-major) = `a` (m x k) `b` (k x n, row-major), plus the old `c` where `add`.
pub(crate) fn gemm(m: usize, k: usize, n: usize, a: View, b: &[f32], add: bool, c: &mut [f32]) {
    assert!(a.holds(m, k) && b.len() >= k * n && c.len() >= m * n);
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("fma") {
            // SAFETY: AVX-512F and FMA were detected on this CPU just above.
            return unsafe { avx512(m, k, n, a, b, add, c) };
        }
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            // SAFETY: AVX2 and FMA were detected on this CPU just above.
            return unsafe { avx2(m, k, n, a, b, add, c) };
        }
    }
    product::<4, 8, false>(m, k, n, a, b, add, c);
}

/// 32 vector registers of 16 lanes: blocks of 8 rows x 32 columns, so that each load of `b`
/// serves 8 multiply-adds.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,fma")]
fn avx512(m: usize, k: usize, n: usize, a: View, b: &[f32], add: bool, c: &mut [f32]) {
    product::<8, 32, true>(m, k, n, a, b, add, c);
}

/// 16 vector registers of 8 lanes: blocks of 4 rows x 16 columns, 8 accumulators with room
/// left for the loads.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn avx2(m: usize, k: usize, n: usize, a: View, b: &[f32], add: bool, c: &mut [f32]) {
    product::<4, 16, true>(m, k, n, a, b, add, c);
}

/// Blocks of `MR` rows, then of 4, then single rows; `WIDE` columns at a time, then the rest.
#[inline(always)]
fn product<const MR: usize, const WIDE: usize, const FUSED: bool>(
    m: usize,
    k: usize,
    n: usize,
    a: View,
    b: &[f32],
    add: bool,
    c: &mut [f32],
) {
    let mut i = 0;
    while i + MR <= m {
        columns::<MR, WIDE, FUSED>(i, k, n, a, b, add, c);
        i += MR;
    }
    while MR > 4 && i + 4 <= m {
        columns::<4, WIDE, FUSED>(i, k, n, a, b, add, c);
        i += 4;
    }
    while i < m {
        columns::<1, WIDE, FUSED>(i, k, n, a, b, add, c);
        i += 1;
    }
}

#[inline(always)]
fn columns<const MR: usize, const WIDE: usize, const FUSED: bool>(
    i: usize,
    k: usize,
    n: usize,
    a: View,
    b: &[f32],
    add: bool,
    c: &mut [f32],
) {
    let mut j = 0;
    while j + WIDE <= n {
        block::<MR, WIDE, FUSED>(i, j, k, n, a, b, add, c);
        j += WIDE;
    }
    // The rest as one block where it is a whole number of 8-lane vectors, so each element
    // of `a` is loaded once for all of it.
    match n - j {
        0 => {}
        8 => block::<MR, 8, FUSED>(i, j, k, n, a, b, add, c),
        16 if WIDE > 16 => block::<MR, 16, FUSED>(i, j, k, n, a, b, add, c),
        24 if WIDE > 24 => block::<MR, 24, FUSED>(i, j, k, n, a, b, add, c),
        32 if WIDE > 32 => block::<MR, 32, FUSED>(i, j, k, n, a, b, add, c),
        40 if WIDE > 40 => block::<MR, 40, FUSED>(i, j, k, n, a, b, add, c),
        48 if WIDE > 48 => block::<MR, 48, FUSED>(i, j, k, n, a, b, add, c),
        56 if WIDE > 56 => block::<MR, 56, FUSED>(i, j, k, n, a, b, add, c),
        _ => {
            while j + 8 <= n {
                block::<MR, 8, FUSED>(i, j, k, n, a, b, add, c);
                j += 8;
            }
            while j < n {
                block::<MR, 1, FUSED>(i, j, k, n, a, b, add, c);
                j += 1;
            }
        }
    }
}

/// The `MR` x `NR` block of `c` at row `i`, column `j`, held in registers over all of `k`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn block<const MR: usize, const NR: usize, const FUSED: bool>(
    i: usize,
    j: usize,
    k: usize,
    n: usize,
    a: View,
    b: &[f32],
    add: bool,
    c: &mut [f32],
) {
    let mut acc = [[0.0f32; NR]; MR];
    if add {
        for (r, row) in acc.iter_mut().enumerate() {
            row.copy_from_slice(&c[(i + r) * n + j..][..NR]);
        }
    }
    for p in 0..k {
        let b_row: &[f32; NR] = b[p * n + j..][..NR].try_into().expect("NR columns");
        for (r, row) in acc.iter_mut().enumerate() {
            let x = a.at(i + r, p);
            for (s, &y) in row.iter_mut().zip(b_row) {
                *s = if FUSED { x.mul_add(y, *s) } else { *s + x * y };
            }
        }
    }
    for (r, row) in acc.iter().enumerate() {
        c[(i + r) * n + j..][..NR].copy_from_slice(row);
    }
}

/// Writes the transpose of `src` (rows x cols, row-major) into `dst` (cols x rows).
pub(crate) fn transpose(src: &[f32], cols: usize, dst: &mut [f32]) {
    let rows = src.len() / cols;
    for (r, row) in src.chunks_exact(cols).enumerate() {
        for (q, &x) in row.iter().enumerate() {
            dst[q * rows + r] = x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The product by its definition, in f64.
    fn reference(m: usize, k: usize, n: usize, a: View, b: &[f32]) -> Vec<f64> {
        let mut c = vec![0.0; m * n];
        for i in 0..m {
            for q in 0..n {
                c[i * n + q] = (0..k)
                    .map(|p| f64::from(a.at(i, p)) * f64::from(b[p * n + q]))
                    .sum();
            }
        }
        c
    }

    #[test]
    fn products_follow_the_strides() {
        // a = [[1, 2], [3, 4]], b = [[5, 6], [7, 8]].
        let (a, b) = ([1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]);
        let mut c = [1.0; 4];
        gemm(2, 2, 2, View::rows(&a, 2), &b, true, &mut c);
        assert_eq!(c, [20.0, 23.0, 44.0, 51.0]);
        gemm(2, 2, 2, View::transposed(&a, 2), &b, false, &mut c);
        assert_eq!(c, [26.0, 30.0, 38.0, 44.0]);
    }

    #[test]
    fn every_block_size_and_tail_matches_the_definition() {
        // Shapes that exercise every block width, the row tail and both operand layouts.
        for (m, k, n) in [
            (12, 40, 128),
            (5, 7, 121),
            (1, 1, 1),
            (40, 600, 128),
            (3, 32, 8),
            (12, 128, 40),
            (6, 9, 88),
            (4, 3, 16),
        ] {
            let a: Vec<f32> = (0..m * k).map(|x| ((x * 7) % 13) as f32 - 6.0).collect();
            let b: Vec<f32> = (0..k * n).map(|x| ((x * 5) % 11) as f32 * 0.25).collect();
            let start: Vec<f32> = (0..m * n).map(|x| (x % 3) as f32).collect();
            let mut at = vec![0.0; m * k];
            transpose(&a, k, &mut at);
            for (view, add) in [(View::rows(&a, k), false), (View::transposed(&at, m), true)] {
                let mut c = start.clone();
                gemm(m, k, n, view, &b, add, &mut c);
                let want = reference(m, k, n, view, &b);
                for ((got, want), old) in c.iter().zip(&want).zip(&start) {
                    let want = want + if add { f64::from(*old) } else { 0.0 };
                    assert!((f64::from(*got) - want).abs() <= 1e-6 * want.abs().max(1.0));
                }
            }
        }
    }
}
