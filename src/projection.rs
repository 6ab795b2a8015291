//! Principal components and silhouettes, for looking at generated trajectories (Fig. 8).
//!
//! Pure code. The dimensions here are small (a trajectory step's joint angles), so the
//! covariance's eigenvectors come from cyclic Jacobi rotations rather than an SVD crate.

/// A fitted projection onto the leading principal components.
#[derive(Clone, Debug, PartialEq)]
pub struct Pca {
    /// The data's mean.
    pub mean: Vec<f64>,
    /// Unit axes, largest variance first.
    pub axes: Vec<Vec<f64>>,
    /// Variance along each axis.
    pub variance: Vec<f64>,
}

impl Pca {
    /// Fits `components` axes to `points` (each `dim` wide, row-major in one slice); `None`
    /// without points or with `components` above `dim`.
    pub fn fit(points: &[f64], dim: usize, components: usize) -> Option<Self> {
        let n = points.len().checked_div(dim)?;
        if n == 0 || components > dim {
            return None;
        }
        let mut mean = vec![0.0; dim];
        for p in points.chunks_exact(dim) {
            for (m, x) in mean.iter_mut().zip(p) {
                *m += x / n as f64;
            }
        }
        let mut cov = vec![0.0; dim * dim];
        for p in points.chunks_exact(dim) {
            for r in 0..dim {
                for c in 0..dim {
                    cov[r * dim + c] += (p[r] - mean[r]) * (p[c] - mean[c]) / n as f64;
                }
            }
        }
        let (values, vectors) = symmetric_eigen(&mut cov, dim);
        let mut order: Vec<usize> = (0..dim).collect();
        order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
        let axes = order[..components]
            .iter()
            .map(|&k| (0..dim).map(|r| vectors[r * dim + k]).collect())
            .collect();
        let variance = order[..components].iter().map(|&k| values[k]).collect();
        Some(Self {
            mean,
            axes,
            variance,
        })
    }

    /// The coordinates of `point` along the axes.
    pub fn project(&self, point: &[f64]) -> Vec<f64> {
        self.axes
            .iter()
            .map(|axis| {
                axis.iter()
                    .zip(point.iter().zip(&self.mean))
                    .map(|(a, (x, m))| a * (x - m))
                    .sum()
            })
            .collect()
    }
}

/// Eigenvalues and eigenvectors (columns of the returned row-major matrix) of the symmetric
/// `dim` x `dim` matrix `a`, which is diagonalised in place by cyclic Jacobi rotations.
fn symmetric_eigen(a: &mut [f64], dim: usize) -> (Vec<f64>, Vec<f64>) {
    let mut v = vec![0.0; dim * dim];
    for i in 0..dim {
        v[i * dim + i] = 1.0;
    }
    for _sweep in 0..64 {
        let off: f64 = (0..dim)
            .flat_map(|r| (0..dim).filter(move |&c| c != r).map(move |c| (r, c)))
            .map(|(r, c)| a[r * dim + c] * a[r * dim + c])
            .sum();
        if off < 1e-22 {
            break;
        }
        for p in 0..dim {
            for q in p + 1..dim {
                let apq = a[p * dim + q];
                if apq.abs() < 1e-300 {
                    continue;
                }
                // The rotation that zeroes a[p][q]: cot(2 theta) = (aqq - app) / (2 apq),
                // t = tan(theta) the smaller root of t^2 + 2 cot(2 theta) t - 1 = 0.
                let cot = (a[q * dim + q] - a[p * dim + p]) / (2.0 * apq);
                let t = if cot == 0.0 {
                    1.0
                } else {
                    cot.signum() / (cot.abs() + (cot * cot + 1.0).sqrt())
                };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..dim {
                    let (akp, akq) = (a[k * dim + p], a[k * dim + q]);
                    a[k * dim + p] = c * akp - s * akq;
                    a[k * dim + q] = s * akp + c * akq;
                }
                for k in 0..dim {
                    let (apk, aqk) = (a[p * dim + k], a[q * dim + k]);
                    a[p * dim + k] = c * apk - s * aqk;
                    a[q * dim + k] = s * apk + c * aqk;
                }
                for k in 0..dim {
                    let (vkp, vkq) = (v[k * dim + p], v[k * dim + q]);
                    v[k * dim + p] = c * vkp - s * vkq;
                    v[k * dim + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    ((0..dim).map(|i| a[i * dim + i]).collect(), v)
}

/// The mean silhouette of `points` (Euclidean) under class `labels`: for each point, (b - a)
/// / max(a, b) with a its mean distance to its own class and b to the nearest other class; a
/// point alone in its class counts 0. In [-1, 1]; `None` unless there are two classes.
pub fn silhouette(points: &[Vec<f64>], labels: &[usize]) -> Option<f64> {
    let classes = labels.iter().max().map_or(0, |m| m + 1);
    let sizes: Vec<usize> = (0..classes)
        .map(|c| labels.iter().filter(|&&l| l == c).count())
        .collect();
    if sizes.iter().filter(|&&s| s > 0).count() < 2 {
        return None;
    }
    let dist = |a: &[f64], b: &[f64]| -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt()
    };
    let total: f64 = points
        .iter()
        .zip(labels)
        .map(|(p, &l)| {
            if sizes[l] < 2 {
                return 0.0;
            }
            let mut sums = vec![0.0; classes];
            for (q, &m) in points.iter().zip(labels) {
                sums[m] += dist(p, q);
            }
            let a = sums[l] / (sizes[l] - 1) as f64;
            let b = (0..classes)
                .filter(|&c| c != l && sizes[c] > 0)
                .map(|c| sums[c] / sizes[c] as f64)
                .fold(f64::INFINITY, f64::min);
            if a.max(b) == 0.0 {
                0.0
            } else {
                (b - a) / a.max(b)
            }
        })
        .sum();
    Some(total / points.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_axis_follows_the_spread() {
        // Points along (1, 2, 0) with a little spread along z.
        let points: Vec<f64> = (0..20)
            .flat_map(|i| {
                let t = i as f64 - 10.0;
                [1.0 + t, 2.0 + 2.0 * t, 0.1 * (i % 3) as f64]
            })
            .collect();
        let pca = Pca::fit(&points, 3, 2).unwrap();
        let axis = &pca.axes[0];
        let along = (axis[0] + 2.0 * axis[1]).abs() / 5f64.sqrt();
        assert!((along - 1.0).abs() < 1e-6, "{axis:?}");
        assert!(pca.variance[0] > 100.0 * pca.variance[1]);
        let norm: f64 = pca.axes[1].iter().map(|x| x * x).sum();
        assert!((norm - 1.0).abs() < 1e-9);
        let dot: f64 = axis.iter().zip(&pca.axes[1]).map(|(a, b)| a * b).sum();
        assert!(dot.abs() < 1e-9);
        assert!(pca.project(&pca.mean).iter().all(|x| x.abs() < 1e-12));
    }

    #[test]
    fn eigenpairs_reconstruct_the_matrix() {
        let m = [4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 1.0];
        let (values, v) = symmetric_eigen(&mut m.clone(), 3);
        for r in 0..3 {
            for c in 0..3 {
                let back: f64 = (0..3)
                    .map(|k| v[r * 3 + k] * values[k] * v[c * 3 + k])
                    .sum();
                assert!((back - m[r * 3 + c]).abs() < 1e-10);
            }
        }
    }

    #[test]
    fn silhouettes_tell_clusters_apart() {
        let tight = vec![vec![0.0], vec![0.1], vec![5.0], vec![5.1]];
        let s = silhouette(&tight, &[0, 0, 1, 1]).unwrap();
        assert!(s > 0.95, "{s}");
        let mixed = silhouette(&tight, &[0, 1, 0, 1]).unwrap();
        assert!(mixed < 0.0, "{mixed}");
        assert_eq!(silhouette(&tight, &[0, 0, 0, 0]), None);
    }
}
