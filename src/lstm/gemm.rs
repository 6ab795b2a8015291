//! Strided single-precision matrix products, a checked front to `matrixmultiply`.

/// A matrix operand: its data with row and column strides (elements).
#[derive(Clone, Copy)]
pub(crate) struct View<'a> {
    pub data: &'a [f32],
    pub rows: isize,
    pub cols: isize,
}

impl<'a> View<'a> {
    /// A row-major matrix with `cols` columns.
    pub fn rows(data: &'a [f32], cols: usize) -> Self {
        Self {
            data,
            rows: cols as isize,
            cols: 1,
        }
    }

    /// The transpose of a row-major matrix with `cols` columns.
    pub fn transposed(data: &'a [f32], cols: usize) -> Self {
        Self {
            data,
            rows: 1,
            cols: cols as isize,
        }
    }

    fn holds(&self, m: usize, n: usize) -> bool {
        m == 0
            || n == 0
            || ((m - 1) as isize * self.rows + (n - 1) as isize * self.cols)
                < self.data.len() as isize
    }
}

/// `c` (m x n, row-major, `n` columns) = `a` (m x k) `b` (k x n) + `beta` `c`.
pub(crate) fn gemm(m: usize, k: usize, n: usize, a: View, b: View, beta: f32, c: &mut [f32]) {
    assert!(a.holds(m, k) && b.holds(k, n) && c.len() >= m * n);
    // SAFETY: the assertion keeps every index the product reads or writes inside its slice;
    // `c` is borrowed mutably, so it aliases neither operand.
    unsafe {
        matrixmultiply::sgemm(
            m,
            k,
            n,
            1.0,
            a.data.as_ptr(),
            a.rows,
            a.cols,
            b.data.as_ptr(),
            b.rows,
            b.cols,
            beta,
            c.as_mut_ptr(),
            n as isize,
            1,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_follow_the_strides() {
        // a = [[1, 2], [3, 4]], b = [[5, 6], [7, 8]].
        let (a, b) = ([1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]);
        let mut c = [1.0; 4];
        gemm(2, 2, 2, View::rows(&a, 2), View::rows(&b, 2), 1.0, &mut c);
        assert_eq!(c, [20.0, 23.0, 44.0, 51.0]);
        gemm(
            2,
            2,
            2,
            View::transposed(&a, 2),
            View::rows(&b, 2),
            0.0,
            &mut c,
        );
        assert_eq!(c, [26.0, 30.0, 38.0, 44.0]);
        gemm(
            2,
            2,
            2,
            View::rows(&a, 2),
            View::transposed(&b, 2),
            0.0,
            &mut c,
        );
        assert_eq!(c, [17.0, 23.0, 39.0, 53.0]);
    }
}
