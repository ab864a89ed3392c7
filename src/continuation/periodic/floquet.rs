//! Floquet multipliers from the collocation system.
//!
//! On mesh interval `j` the linearised collocation equations at fixed `T`
//! and `p` (the discrete variational equation `v' = T f_x(u(τ), p) v`) map
//! the value `v_{j,0}` at the interval's first node to all its other nodes,
//! `v_{j,i} = Y_{j,i} v_{j,0}` (one dense LU of size `n NCOL` per interval).
//! The monodromy matrix is the product `M = Y_{NTST−1,m} ⋯ Y_{0,m}`, its
//! eigenvalues the Floquet multipliers; one of them is the trivial
//! multiplier `1` (the direction `u'` of the orbit), whose distance from 1
//! is an accuracy check of the discretisation.

use super::super::error::{ContinuationError, Result};
use super::collocation::{Orbit, Scheme};
use nalgebra::{Complex, DMatrix, DVector};

/// Per-interval transfer matrices `Y_j` (`n NCOL × n`: nodes `1..=NCOL` from node 0).
pub(crate) fn transfer_blocks(o: &Orbit, s: &Scheme, tfx: &[f64]) -> Result<Vec<DMatrix<f64>>> {
    let n = o.n;
    let m = s.m;
    let mut out = Vec::with_capacity(o.ntst);
    for j in 0..o.ntst {
        let h = o.mesh[j + 1] - o.mesh[j];
        let mut e = DMatrix::<f64>::zeros(n * m, n * m);
        let mut c0 = DMatrix::<f64>::zeros(n * m, n);
        for k in 0..m {
            let base = (j * m + k) * n * n;
            for i in 0..=m {
                let d = s.dlag[k][i] / h;
                let l = s.lag[k][i];
                for a in 0..n {
                    for b in 0..n {
                        let mut v = -l * tfx[base + a * n + b];
                        if a == b {
                            v += d;
                        }
                        if i == 0 {
                            c0[(k * n + a, b)] = v;
                        } else {
                            e[(k * n + a, (i - 1) * n + b)] = v;
                        }
                    }
                }
            }
        }
        let lu = e.lu();
        let y = lu
            .solve(&(-c0))
            .ok_or(ContinuationError::SingularJacobian { context: "collocation block of the variational equation" })?;
        out.push(y);
    }
    Ok(out)
}

/// The monodromy matrix `M = ∏ Y_{j,NCOL}`.
pub(crate) fn monodromy(n: usize, m: usize, blocks: &[DMatrix<f64>]) -> DMatrix<f64> {
    let mut mono = DMatrix::<f64>::identity(n, n);
    for y in blocks {
        let last = y.rows((m - 1) * n, n).into_owned();
        mono = last * mono;
    }
    mono
}

/// All eigenvalues of a dense real matrix (faer's nonsymmetric solver).
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    if a.iter().any(|v| !v.is_finite()) {
        return Err(ContinuationError::NonFinite { context: "monodromy matrix" });
    }
    let n = a.nrows();
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let ev = m
        .eigenvalues()
        .map_err(|e| ContinuationError::EigenFailed { reason: format!("monodromy eigenvalues: {e:?}") })?;
    Ok(ev.into_iter().map(|c| Complex::new(c.re, c.im)).collect())
}

/// Floquet multipliers of an orbit: the nontrivial ones (sorted by
/// decreasing modulus) and the trivial one (closest to `1`).
#[derive(Clone, Debug, PartialEq)]
pub struct Multipliers {
    /// The `n − 1` nontrivial multipliers, largest modulus first.
    pub nontrivial: Vec<Complex<f64>>,
    /// The multiplier closest to `1` (the orbit's own direction).
    pub trivial: Complex<f64>,
}

impl Multipliers {
    /// `|μ_trivial − 1|`: the accuracy check of the discretisation.
    pub fn trivial_error(&self) -> f64 {
        (self.trivial - Complex::new(1.0, 0.0)).norm()
    }

    /// Number of nontrivial multipliers with `|μ| > 1 + max(tol, 10 |μ_triv − 1|)`
    /// (a multiplier is counted unstable only beyond the measured accuracy).
    pub fn unstable(&self, tol: f64) -> usize {
        let t = tol.max(10.0 * self.trivial_error());
        self.nontrivial.iter().filter(|m| m.norm() > 1.0 + t).count()
    }
}

pub(crate) fn split_multipliers(mut ev: Vec<Complex<f64>>) -> Multipliers {
    let one = Complex::new(1.0, 0.0);
    let k = (0..ev.len()).min_by(|&a, &b| (ev[a] - one).norm().total_cmp(&(ev[b] - one).norm())).unwrap_or(0);
    let trivial = if ev.is_empty() { one } else { ev.remove(k) };
    ev.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    Multipliers { nontrivial: ev, trivial }
}

/// The real eigenvector of `M` for the real eigenvalue `mu` (null vector of `M − μ I`).
pub(crate) fn real_eigenvector(mono: &DMatrix<f64>, mu: f64) -> Result<DVector<f64>> {
    let n = mono.nrows();
    let a = mono - DMatrix::<f64>::identity(n, n) * mu;
    let svd = a
        .try_svd(false, true, 1e-15, 10_000)
        .ok_or_else(|| ContinuationError::EigenFailed { reason: "SVD of M − μI did not converge".into() })?;
    let vt = svd.v_t.ok_or_else(|| ContinuationError::EigenFailed { reason: "SVD without V".into() })?;
    let k = (0..n)
        .min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]))
        .unwrap_or(0);
    Ok(DVector::from_iterator(n, vt.row(k).iter().copied()))
}

/// The solution of the discrete variational equation from `v0` at every
/// stored node, over one period (flat, like [`Orbit::u`]), and its end value.
pub(crate) fn propagate(n: usize, m: usize, blocks: &[DMatrix<f64>], v0: &DVector<f64>) -> (Vec<f64>, DVector<f64>) {
    let mut out = Vec::with_capacity(n * m * blocks.len());
    let mut v = v0.clone();
    for y in blocks {
        out.extend(v.iter().copied());
        let all = y * &v;
        for i in 1..m {
            out.extend(all.rows((i - 1) * n, n).iter().copied());
        }
        v = all.rows((m - 1) * n, n).into_owned();
    }
    (out, v)
}
