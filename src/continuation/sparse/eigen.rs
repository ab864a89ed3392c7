//! The few eigenvalues of `f_x` next to the imaginary axis, by shift-invert
//! Krylov–Schur (faer's restarted Arnoldi, [`faer::matrix_free::eigen::partial_eigen`])
//! on `(f_x − σ I)⁻¹` applied through the sparse LU, and a certificate that the
//! count of unstable eigenvalues is complete.

use super::lu::ShiftedLu;
use super::pattern::{SparseLinearization, SparsityPattern};
use crate::continuation::error::{ContinuationError, Result};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::eigen::{partial_eigen, partial_eigen_scratch, PartialEigenParams};
use faer::matrix_free::LinOp;
use faer::prelude::Solve;
use faer::sparse::linalg::solvers::Lu;
use faer::{c64, Col, Mat, MatMut, MatRef, Par};
use nalgebra::Complex;

/// The tracked eigenvalues of `f_x` at one point.
///
/// They are the eigenvalues nearest the shift `σ` ([`super::SparseSettings::shift`]):
/// all eigenvalues inside the disc `|λ − σ| < radius` (as far as the Krylov
/// space sees them), sorted by decreasing real part. An eigenvalue counts as
/// unstable when `Re λ > stability_tol`.
#[derive(Clone, Debug)]
pub struct Spectrum {
    /// Tracked eigenvalues, by decreasing real part; each satisfies
    /// `‖f_x v − λ v‖ ≤ 10⁻⁸ ‖f_x‖₁ ‖v‖` for its computed eigenvector `v`.
    pub eigenvalues: Vec<Complex<f64>>,
    /// Radius of the disc around `σ` inside which every eigenvalue is tracked.
    pub radius: f64,
    /// Number of tracked eigenvalues with `Re λ > stability_tol`.
    pub n_unstable: usize,
    /// Number of those that are non-real.
    pub n_unstable_complex: usize,
    /// `true` if Gershgorin's theorem (row or column discs of `f_x`; real
    /// intervals when `f_x` is symmetric) confines every eigenvalue with
    /// `Re λ > stability_tol` to the tracked disc, so that `n_unstable` is
    /// the exact count of unstable eigenvalues of the full matrix.
    pub certified: bool,
}

/// `(f_x − σ I)⁻¹` as a faer linear operator.
#[derive(Debug)]
struct ShiftInvert<'a> {
    lu: &'a Lu<usize, f64>,
    n: usize,
}

impl LinOp<f64> for ShiftInvert<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.n
    }
    fn ncols(&self) -> usize {
        self.n
    }
    fn apply(&self, mut out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        out.copy_from(rhs);
        self.lu.solve_in_place(out);
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, stack: &mut MemStack) {
        self.apply(out, rhs, par, stack);
    }
}

/// `true` if `λ` is counted as non-real (same rule as the dense engine).
fn is_complex(l: &Complex<f64>) -> bool {
    l.im.abs() > 1e-9 * (1.0 + l.norm())
}

/// Options of one eigen solve.
pub(crate) struct EigenRequest {
    pub nev: usize,
    pub shift: f64,
    pub tol: f64,
    pub max_restarts: usize,
    pub krylov_dim: usize,
    pub stability_tol: f64,
    pub seed: u64,
}

/// Tracked eigenvalues of `f_x` (values `lin.fx` on `pattern`).
///
/// An eigenvalue very close to the shift makes the others converge slowly
/// relative to it; if fewer than `nev − 1` eigenpairs pass, the solve is
/// repeated with the shift moved by half the distance to the second
/// nearest eigenvalue (at most twice), and the largest set is kept.
pub(crate) fn rightmost(
    pattern: &SparsityPattern,
    lin: &SparseLinearization,
    shifted: &mut ShiftedLu,
    req: &EigenRequest,
) -> Result<Spectrum> {
    let want = req.nev.min(pattern.n()).saturating_sub(1).max(1);
    let mut best = attempt(pattern, lin, shifted, req, req.shift);
    for _ in 0..2 {
        let (sigma, spec) = match &best {
            Ok((sg, sp)) if sp.eigenvalues.len() < want => (*sg, sp),
            _ => break,
        };
        let mut d: Vec<f64> = spec.eigenvalues.iter().map(|l| (l - sigma).norm()).collect();
        d.sort_by(f64::total_cmp);
        let step = 0.5 * d.get(1).copied().unwrap_or(d[0].max(1e-3));
        let again = attempt(pattern, lin, shifted, req, sigma + step);
        if let Ok((_, sp2)) = &again {
            if sp2.eigenvalues.len() > spec.eigenvalues.len() {
                best = again;
            }
        }
    }
    best.map(|(_, s)| s)
}

fn attempt(
    pattern: &SparsityPattern,
    lin: &SparseLinearization,
    shifted: &mut ShiftedLu,
    req: &EigenRequest,
    shift: f64,
) -> Result<(f64, Spectrum)> {
    let n = pattern.n();
    let norm1 = (0..n)
        .map(|j| lin.fx[pattern.col_ptr()[j]..pattern.col_ptr()[j + 1]].iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0f64, f64::max);
    if !norm1.is_finite() {
        return Err(ContinuationError::NonFinite { context: "stability Jacobian" });
    }
    let scale = norm1.max(f64::MIN_POSITIVE);
    // A shift that is (numerically) an eigenvalue: move it slightly.
    let mut sigma = shift;
    let mut tries = 0;
    loop {
        match shifted.factor(&lin.fx, sigma) {
            Ok(()) => break,
            Err(ContinuationError::SingularJacobian { .. }) if tries < 3 => {
                tries += 1;
                sigma += 1e-7 * scale * tries as f64;
            }
            Err(e) => return Err(e),
        }
    }
    let lu = shifted.lu().ok_or(ContinuationError::SingularJacobian { context: "shifted Jacobian f_x - sigma I" })?;
    let op = ShiftInvert { lu, n };
    let nev = req.nev.min(n);
    let params = PartialEigenParams { max_dim: req.krylov_dim, max_restarts: req.max_restarts, ..Default::default() };
    let mut seed = req.seed;
    let mut v0 = Col::<f64>::from_fn(n, |_| {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    });
    let nrm = v0.norm_l2();
    v0 /= nrm;
    let mut vecs = Mat::<c64>::zeros(n, nev);
    let mut vals = vec![c64::new(0.0, 0.0); nev];
    let par = Par::Seq;
    let mut mem = MemBuffer::new(partial_eigen_scratch(&op, nev, par, params));
    let info = partial_eigen(vecs.as_mut(), &mut vals, &op, v0.as_ref(), req.tol, par, MemStack::new(&mut mem), params);
    let m = info.n_converged_eigen;
    if m == 0 {
        return Err(ContinuationError::EigenFailed { reason: "shift-invert Krylov-Schur converged no eigenvalue".into() });
    }
    // λ = σ + 1/μ, verified by the residual of the eigenpair
    let mut found: Vec<(Complex<f64>, usize)> = Vec::with_capacity(m);
    for (k, mu) in vals.iter().take(m).enumerate() {
        let mu = Complex::new(mu.re, mu.im);
        if mu.norm() == 0.0 || !mu.re.is_finite() || !mu.im.is_finite() {
            continue;
        }
        let lam = Complex::new(sigma, 0.0) + Complex::new(1.0, 0.0) / mu;
        let v = vecs.col(k);
        let mut res = vec![Complex::new(0.0, 0.0); n];
        let mut vn = 0.0;
        for j in 0..n {
            let vj = Complex::new(v[j].re, v[j].im);
            vn += vj.norm_sqr();
            for kk in pattern.col_ptr()[j]..pattern.col_ptr()[j + 1] {
                res[pattern.row_idx()[kk]] += vj * lin.fx[kk];
            }
            res[j] -= lam * vj;
        }
        let rn = res.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
        if rn <= 1e-8 * scale * vn.sqrt() {
            found.push((lam, k));
        }
    }
    if found.is_empty() {
        return Err(ContinuationError::EigenFailed { reason: "no eigenpair passed the residual check".into() });
    }
    // nearest first; a complex eigenvalue whose conjugate is missing is dropped
    found.sort_by(|a, b| (a.0 - sigma).norm().total_cmp(&(b.0 - sigma).norm()));
    let mut lams: Vec<Complex<f64>> = found.iter().map(|f| f.0).collect();
    while let Some(last) = lams.last().copied() {
        if is_complex(&last) && !lams.iter().any(|l| (l - last.conj()).norm() <= 1e-8 * (1.0 + last.norm())) {
            lams.pop();
        } else {
            break;
        }
    }
    if lams.is_empty() {
        return Err(ContinuationError::EigenFailed { reason: "no eigenvalue with its conjugate".into() });
    }
    let radius = lams.iter().map(|l| (l - sigma).norm()).fold(0.0f64, f64::max);
    let tol = req.stability_tol;
    let n_unstable = lams.iter().filter(|l| l.re > tol).count();
    let n_unstable_complex = lams.iter().filter(|l| l.re > tol && is_complex(l)).count();
    let certified = gershgorin_inside(pattern, &lin.fx, sigma, radius, tol);
    lams.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    Ok((sigma, Spectrum { eigenvalues: lams, radius, n_unstable, n_unstable_complex, certified }))
}

/// Whether Gershgorin's theorem puts every eigenvalue with `Re λ > tol`
/// strictly inside `|λ − σ| < radius`.
fn gershgorin_inside(pattern: &SparsityPattern, fx: &[f64], sigma: f64, radius: f64, tol: f64) -> bool {
    let n = pattern.n();
    let mut diag = vec![0.0; n];
    let mut row_off = vec![0.0; n];
    let mut col_off = vec![0.0; n];
    let mut symmetric = true;
    for j in 0..n {
        for k in pattern.col_ptr()[j]..pattern.col_ptr()[j + 1] {
            let i = pattern.row_idx()[k];
            let v = fx[k];
            if i == j {
                diag[j] = v;
            } else {
                row_off[i] += v.abs();
                col_off[j] += v.abs();
                if symmetric {
                    let t = pattern.position(j, i).map(|q| fx[q]).unwrap_or(0.0);
                    if (t - v).abs() > 1e-14 * (t.abs() + v.abs()) {
                        symmetric = false;
                    }
                }
            }
        }
    }
    // farthest point from σ of disc (or interval) ∩ {Re > tol}
    let fits = |off: &[f64]| {
        (0..n).all(|i| {
            let (c, r) = (diag[i], off[i]);
            if c + r <= tol {
                return true;
            }
            let far = if symmetric {
                let lo = (c - r).max(tol);
                (c + r - sigma).abs().max((lo - sigma).abs())
            } else {
                (c - sigma).abs() + r
            };
            far < radius
        })
    };
    fits(&row_off) || fits(&col_off)
}
