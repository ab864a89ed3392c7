//! Dense solves for small fixed-size systems over dual numbers.
//!
//! nalgebra's decompositions need `ComplexField`, which a generic
//! [`DualScalar`] does not provide (and whose method names clash with
//! [`num_dual::DualNum`]'s), so the few 2x2 to 7x7 solves the model needs are
//! done here by Gaussian elimination with partial pivoting on the real part.

use super::scalar::DualScalar;
use nalgebra::{SMatrix, SVector};

/// Solve `M X = B` for `X` (`N x K`), Gaussian elimination with partial
/// pivoting on the real parts. Returns `None` when a pivot is exactly zero or
/// not finite (a singular or ill-defined system).
pub fn solve<D: DualScalar, const N: usize, const K: usize>(
    m: &SMatrix<D, N, N>,
    b: &SMatrix<D, N, K>,
) -> Option<SMatrix<D, N, K>> {
    let mut a = *m;
    let mut x = *b;
    for col in 0..N {
        // pivot
        let mut piv = col;
        let mut best = a[(col, col)].re().abs();
        for r in (col + 1)..N {
            let v = a[(r, col)].re().abs();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return None;
        }
        if piv != col {
            a.swap_rows(col, piv);
            x.swap_rows(col, piv);
        }
        let inv = a[(col, col)].recip();
        for r in (col + 1)..N {
            // no skip of `f == 0`: a dual number compares by its real part
            // only, and an entry with a vanishing real part (e.g. at
            // delta = 0) still carries derivative parts
            let f = a[(r, col)] * inv;
            for cc in col..N {
                let t = a[(col, cc)];
                a[(r, cc)] -= f * t;
            }
            for k in 0..K {
                let t = x[(col, k)];
                x[(r, k)] -= f * t;
            }
        }
    }
    for col in (0..N).rev() {
        let inv = a[(col, col)].recip();
        for k in 0..K {
            let mut s = x[(col, k)];
            for cc in (col + 1)..N {
                s -= a[(col, cc)] * x[(cc, k)];
            }
            x[(col, k)] = s * inv;
        }
    }
    Some(x)
}

/// Solve `M x = b` for a vector right-hand side.
pub fn solve_vec<D: DualScalar, const N: usize>(
    m: &SMatrix<D, N, N>,
    b: &SVector<D, N>,
) -> Option<SVector<D, N>> {
    solve::<D, N, 1>(m, b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn solves_against_nalgebra_lu() {
        let m = Matrix3::new(0.0, 2.0, 1.0, 1.0, -1.0, 3.0, 4.0, 0.5, -2.0);
        let b = Vector3::new(1.0, 2.0, 3.0);
        let x = solve_vec(&m, &b).unwrap();
        let y = m.lu().solve(&b).unwrap();
        assert!((x - y).norm() < 1e-14);
    }

    #[test]
    fn singular_is_none() {
        let m = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0);
        assert!(solve_vec(&m, &Vector3::new(1.0, 2.0, 3.0)).is_none());
    }
}
