//! LU factorisation of a banded matrix without pivoting.
//!
//! A B-spline collocation matrix is totally positive, so Gaussian elimination without
//! pivoting is stable on it (de Boor, *A Practical Guide to Splines*, ch. XIII) and keeps the
//! factors inside the band: `O(n p^2)` work and `O(n p)` storage instead of a dense `O(n^3)`.

use nalgebra::Vector3;

use crate::spline::SplineError;

/// An `n x n` matrix with `bandwidth` diagonals on each side of the main one, stored row by
/// row as `2 bandwidth + 1` entries; after [`BandedLu::factor`] it holds `L` (unit diagonal,
/// below) and `U` (diagonal and above).
#[derive(Debug, Clone)]
pub(crate) struct BandedLu {
    n: usize,
    bandwidth: usize,
    band: Vec<f64>,
}

impl BandedLu {
    /// A zero matrix.
    pub(crate) fn zeros(n: usize, bandwidth: usize) -> Self {
        Self { n, bandwidth, band: vec![0.0; n * (2 * bandwidth + 1)] }
    }

    fn index(&self, row: usize, col: usize) -> usize {
        debug_assert!(col + self.bandwidth >= row && col <= row + self.bandwidth);
        row * (2 * self.bandwidth + 1) + (col + self.bandwidth - row)
    }

    /// Sets entry `(row, col)`, which must lie in the band.
    pub(crate) fn set(&mut self, row: usize, col: usize, value: f64) {
        let i = self.index(row, col);
        self.band[i] = value;
    }

    /// Factors the matrix in place.
    pub(crate) fn factor(mut self) -> Result<Self, SplineError> {
        let (n, w) = (self.n, self.bandwidth);
        for k in 0..n {
            let pivot = self.band[self.index(k, k)];
            if !(pivot.abs() > f64::MIN_POSITIVE) {
                return Err(SplineError::SingularSystem { row: k });
            }
            for i in k + 1..=(k + w).min(n - 1) {
                let ik = self.index(i, k);
                let l = self.band[ik] / pivot;
                self.band[ik] = l;
                if l != 0.0 {
                    for j in k + 1..=(k + w).min(n - 1) {
                        let (ij, kj) = (self.index(i, j), self.index(k, j));
                        self.band[ij] -= l * self.band[kj];
                    }
                }
            }
        }
        Ok(self)
    }

    /// Solves `A x = b` with the factors, for vector-valued right-hand sides.
    pub(crate) fn solve(&self, b: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
        let (n, w) = (self.n, self.bandwidth);
        assert_eq!(b.len(), n, "right-hand side length");
        let mut x = b.to_vec();
        for i in 0..n {
            for k in i.saturating_sub(w)..i {
                let l = self.band[self.index(i, k)];
                let xk = x[k];
                x[i] -= l * xk;
            }
        }
        for i in (0..n).rev() {
            for j in i + 1..=(i + w).min(n - 1) {
                let u = self.band[self.index(i, j)];
                let xj = x[j];
                x[i] -= u * xj;
            }
            x[i] /= self.band[self.index(i, i)];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// A banded, diagonally dominant test matrix as dense and banded.
    fn matrix(n: usize, w: usize) -> (DMatrix<f64>, BandedLu) {
        let mut dense = DMatrix::zeros(n, n);
        let mut banded = BandedLu::zeros(n, w);
        for i in 0..n {
            for j in i.saturating_sub(w)..=(i + w).min(n - 1) {
                #[allow(clippy::cast_precision_loss)]
                let v = if i == j {
                    4.0 + i as f64 * 0.01
                } else {
                    1.0 / (1.0 + (i + 2 * j) as f64 % 3.0)
                };
                dense[(i, j)] = v;
                banded.set(i, j, v);
            }
        }
        (dense, banded)
    }

    #[test]
    fn banded_solve_agrees_with_dense_lu() {
        for (n, w) in [(1, 0), (5, 1), (12, 3), (40, 3), (9, 8)] {
            let (dense, banded) = matrix(n, w);
            let lu = banded.factor().unwrap();
            #[allow(clippy::cast_precision_loss)]
            let b: Vec<Vector3<f64>> =
                (0..n).map(|i| Vector3::new(i as f64, 1.0, -(i as f64).sqrt())).collect();
            let x = lu.solve(&b);
            let dense_lu = dense.clone().lu();
            for c in 0..3 {
                let rhs = nalgebra::DVector::from_iterator(n, b.iter().map(|v| v[c]));
                let expected = dense_lu.solve(&rhs).unwrap();
                for i in 0..n {
                    assert!((x[i][c] - expected[i]).abs() < 1e-12, "n {n} w {w}");
                }
            }
        }
    }

    #[test]
    fn zero_pivot_is_an_error() {
        let m = BandedLu::zeros(3, 1);
        assert!(matches!(m.factor(), Err(SplineError::SingularSystem { row: 0 })));
    }
}
