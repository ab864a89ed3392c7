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

/// Eigenvalues of the product `M = Y_{N−1} ⋯ Y_0` without forming it:
/// the periodic QR (subspace) iteration. From `Q_0 = I`, each sweep factors
/// `Y_j Q_j = Q_{j+1} R_j` (Householder QR, `diag R_j ≥ 0`) around the
/// period, so that `M Q_0 = Q_N P`, `P = R_{N−1} ⋯ R_0` upper triangular,
/// and `Q_0ᵀ M Q_0 = B P` with the orthogonal `B = Q_0ᵀ Q_N`; the next sweep
/// starts from `Q_N`. As for the QR algorithm on `M`, `Q_0` converges to
/// Schur vectors (at the rate of the ratio of consecutive moduli per sweep),
/// `B` to a block-diagonal matrix of `±1` and `2 × 2` rotations (complex
/// pairs, or two real multipliers of one modulus), and the eigenvalues are
/// those of the diagonal blocks `B_kk P_kk`, where the diagonal block of the
/// product of upper-triangular matrices is the product of their diagonal
/// blocks. That product is accumulated in normalised form with its scale in
/// a logarithm, so multipliers spanning hundreds of decades come out with
/// small relative error each, where the eigenvalues of the formed product
/// are accurate only to `ε ‖M‖`.
///
/// Errors: [`ContinuationError::EigenFailed`] if `B` is not block diagonal
/// to `1e-13` after `max_sweeps` sweeps (moduli too close to separate in
/// that many powers of `M`), or on non-finite input.
pub(crate) fn periodic_qr_eigenvalues(n: usize, ys: &[DMatrix<f64>], max_sweeps: usize) -> Result<Vec<Complex<f64>>> {
    if ys.iter().any(|y| y.iter().any(|v| !v.is_finite())) {
        return Err(ContinuationError::NonFinite { context: "transfer matrices" });
    }
    const TOL: f64 = 1e-13;
    let mut q = DMatrix::<f64>::identity(n, n);
    for _ in 0..max_sweeps.max(1) {
        let q0 = q.clone();
        let mut rs = Vec::with_capacity(ys.len());
        for y in ys {
            let (qq, mut r) = (y * &q).qr().unpack();
            q = qq;
            for c in 0..n {
                if r[(c, c)] < 0.0 {
                    q.column_mut(c).neg_mut();
                    r.row_mut(c).neg_mut();
                }
            }
            rs.push(r);
        }
        let b = q0.transpose() * &q;
        // diagonal blocks: 2 × 2 where the subdiagonal entry of B is not small
        let mut blocks = Vec::new();
        let mut i = 0;
        while i < n {
            let two = i + 1 < n && b[(i + 1, i)].abs() > TOL;
            blocks.push((i, if two { 2 } else { 1 }));
            i += if two { 2 } else { 1 };
        }
        let inside = |r: usize, c: usize| blocks.iter().any(|&(s, w)| r >= s && r < s + w && c >= s && c < s + w);
        let off = (0..n).flat_map(|r| (0..r).map(move |c| (r, c))).filter(|&(r, c)| !inside(r, c)).fold(0.0f64, |m, (r, c)| m.max(b[(r, c)].abs()));
        if off > TOL {
            continue;
        }
        let mut ev = Vec::with_capacity(n);
        for &(s, w) in &blocks {
            // P_kk = Π R_j,kk normalised: W e^{lg}
            let mut wm = DMatrix::<f64>::identity(w, w);
            let mut lg = 0.0;
            for r in &rs {
                wm = r.view((s, s), (w, w)) * wm;
                let nrm = wm.amax();
                if !(nrm > 0.0 && nrm.is_finite()) {
                    return Err(ContinuationError::EigenFailed { reason: "singular transfer matrix in the periodic QR".into() });
                }
                wm /= nrm;
                lg += nrm.ln();
            }
            let blk = b.view((s, s), (w, w)) * &wm;
            let scale = lg.exp();
            if w == 1 {
                ev.push(Complex::new(blk[(0, 0)] * scale, 0.0));
            } else {
                // det(B_kk W) = det(B_kk) W_00 W_11 (W upper triangular): no
                // cancellation; real roots by the stable quadratic formula
                let bk = b.view((s, s), (2, 2));
                let det = (bk[(0, 0)] * bk[(1, 1)] - bk[(0, 1)] * bk[(1, 0)]) * wm[(0, 0)] * wm[(1, 1)];
                let tr = blk[(0, 0)] + blk[(1, 1)];
                let disc = tr * tr / 4.0 - det;
                if disc >= 0.0 {
                    let big = tr / 2.0 + disc.sqrt().copysign(tr);
                    let small = if big != 0.0 { det / big } else { 0.0 };
                    ev.push(Complex::new(big * scale, 0.0));
                    ev.push(Complex::new(small * scale, 0.0));
                } else {
                    let im = (-disc).sqrt();
                    ev.push(Complex::new(tr / 2.0, im) * scale);
                    ev.push(Complex::new(tr / 2.0, -im) * scale);
                }
            }
        }
        return Ok(ev);
    }
    Err(ContinuationError::EigenFailed { reason: format!("periodic QR: Schur vectors not converged in {max_sweeps} sweeps") })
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
