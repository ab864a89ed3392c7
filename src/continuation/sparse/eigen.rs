//! The few eigenvalues of `f_x` next to the imaginary axis, by shift-invert
//! Arnoldi (restarted, warm-started from the previous point's eigenvectors)
//! on `(f_x − σ I)⁻¹` applied through the sparse LU, and a certificate that the
//! count of unstable eigenvalues is complete.

use super::lu::ShiftedLu;
use super::pattern::{SparseLinearization, SparsityPattern};
use crate::continuation::error::{ContinuationError, Result};
use faer::linalg::solvers::Eigen;
use faer::{ColRef, Mat};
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

/// The `nev` eigenpairs `(μ, y)` of largest `|μ|` of `(f_x − σ I)⁻¹`
/// (applied through its sparse LU) by Arnoldi with classical Gram–Schmidt
/// and one reorthogonalisation, from the start vector `v0`, Krylov
/// dimension `m` (at most `n`); while some of the `nev` Ritz pairs have a
/// residual `|h_{m+1,m}| |e_mᵀ s| > tol |μ|`, restarted from the sum of the
/// wanted Ritz vectors with a Krylov dimension growing by half (at most
/// `max_restarts` restarts). Returns the Ritz values and unit Ritz vectors.
fn arnoldi(lu: &ShiftedLu, n: usize, nev: usize, v0: &[f64], m: usize, tol: f64, max_restarts: usize) -> Option<(Vec<Complex<f64>>, Vec<Vec<Complex<f64>>>)> {
    let nev = nev.min(n);
    let mut m = m.clamp(nev.min(n), n);
    let mut start: Vec<f64> = v0.to_vec();
    for restart in 0..=max_restarts {
        let nrm = start.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(nrm.is_finite() && nrm > 0.0) {
            return None;
        }
        // Krylov basis (columns) and Hessenberg matrix
        let mut v = Mat::<f64>::zeros(n, m + 1);
        for (i, x) in start.iter().enumerate() {
            v[(i, 0)] = x / nrm;
        }
        let mut h = Mat::<f64>::zeros(m + 1, m);
        let mut size = m;
        let mut beta = 0.0;
        let mut w = vec![0.0; n];
        for j in 0..m {
            w.copy_from_slice(v.col(j).try_as_col_major().unwrap().as_slice());
            lu.solve_in_place(&mut w).ok()?;
            let mut wc = ColRef::from_slice(&w).to_owned();
            let wn0 = wc.norm_l2();
            let basis = v.as_ref().subcols(0, j + 1);
            // classical Gram–Schmidt, twice
            for _ in 0..2 {
                let c = basis.transpose() * &wc;
                wc -= basis * &c;
                for i in 0..=j {
                    h[(i, j)] += c[i];
                }
            }
            beta = wc.norm_l2();
            h[(j + 1, j)] = beta;
            if beta <= 1e-14 * wn0 {
                // an invariant subspace: its Ritz pairs are exact
                size = j + 1;
                beta = 0.0;
                break;
            }
            wc /= beta;
            v.col_mut(j + 1).copy_from(&wc);
        }
        let hm = h.as_ref().submatrix(0, 0, size, size).to_owned();
        let evd = Eigen::new_from_real(hm.as_ref()).ok()?;
        let (s, u) = (evd.S(), evd.U());
        let mut order: Vec<usize> = (0..size).collect();
        order.sort_by(|&a, &b| s[b].norm().total_cmp(&s[a].norm()));
        let k = nev.min(size);
        let mut vals = Vec::with_capacity(k);
        let mut ok = true;
        let mut y_re = Mat::<f64>::zeros(size, k);
        let mut y_im = Mat::<f64>::zeros(size, k);
        for (c, &i) in order.iter().take(k).enumerate() {
            let yn = (0..size).map(|r| u[(r, i)].re.powi(2) + u[(r, i)].im.powi(2)).sum::<f64>().sqrt();
            let mu = Complex::new(s[i].re, s[i].im);
            if beta * Complex::new(u[(size - 1, i)].re, u[(size - 1, i)].im).norm() / yn > tol * mu.norm() {
                ok = false;
            }
            for r in 0..size {
                y_re[(r, c)] = u[(r, i)].re / yn;
                y_im[(r, c)] = u[(r, i)].im / yn;
            }
            vals.push(mu);
        }
        let basis = v.as_ref().subcols(0, size);
        let (x_re, x_im) = (basis * &y_re, basis * &y_im);
        let vecs: Vec<Vec<Complex<f64>>> = (0..k).map(|c| (0..n).map(|i| Complex::new(x_re[(i, c)], x_im[(i, c)])).collect()).collect();
        if ok || restart == max_restarts || size < m {
            return Some((vals, vecs));
        }
        start = warm_start(&vecs, n);
        m = (m + m / 2).min(n);
    }
    None
}

/// A real start vector spanning the given (complex) vectors: the sum of
/// their normalised real and imaginary parts.
fn warm_start(vecs: &[Vec<Complex<f64>>], n: usize) -> Vec<f64> {
    let mut out = vec![0.0; n];
    for x in vecs {
        for part in [0, 1] {
            let comp = |c: &Complex<f64>| if part == 0 { c.re } else { c.im };
            let nr = x.iter().map(|c| comp(c).powi(2)).sum::<f64>().sqrt();
            if nr > 0.0 {
                out.iter_mut().zip(x).for_each(|(o, c)| *o += comp(c) / nr);
            }
        }
    }
    out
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

/// Default Krylov dimension for `nev` wanted eigenvalues.
fn default_krylov(nev: usize) -> usize {
    4 * nev + 12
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
    warm: &mut Vec<f64>,
) -> Result<Spectrum> {
    let want = req.nev.min(pattern.n()).saturating_sub(1).max(1);
    let mut best = attempt(pattern, lin, shifted, req, req.shift, warm);
    for _ in 0..2 {
        let (sigma, spec) = match &best {
            Ok((sg, sp)) if sp.eigenvalues.len() < want => (*sg, sp),
            _ => break,
        };
        let mut d: Vec<f64> = spec.eigenvalues.iter().map(|l| (l - sigma).norm()).collect();
        d.sort_by(f64::total_cmp);
        let step = 0.5 * d.get(1).copied().unwrap_or(d[0].max(1e-3));
        let again = attempt(pattern, lin, shifted, req, sigma + step, warm);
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
    warm: &mut Vec<f64>,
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
    let lu = &*shifted;
    let nev = req.nev.min(n);
    // warm start from the previous point's eigenvectors (seed 1), else a
    // pseudo-random vector (an independent check of a changed count)
    let v0: Vec<f64> = if req.seed == 1 && warm.len() == n {
        warm.clone()
    } else {
        let mut seed = req.seed;
        (0..n)
            .map(|_| {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
            })
            .collect()
    };
    let m = if req.krylov_dim == 0 { default_krylov(nev) } else { req.krylov_dim };
    let (vals, vecs) = arnoldi(lu, n, nev, &v0, m, req.tol, req.max_restarts)
        .ok_or_else(|| ContinuationError::EigenFailed { reason: "shift-invert Arnoldi broke down".into() })?;
    let m = vals.len();
    // λ = σ + 1/μ, verified by the residual of the eigenpair
    let mut found: Vec<(Complex<f64>, usize)> = Vec::with_capacity(m);
    for (k, &mu) in vals.iter().take(m).enumerate() {
        if mu.norm() == 0.0 || !mu.re.is_finite() || !mu.im.is_finite() {
            continue;
        }
        let lam = Complex::new(sigma, 0.0) + Complex::new(1.0, 0.0) / mu;
        let v = &vecs[k];
        let mut res = vec![Complex::new(0.0, 0.0); n];
        let mut vn = 0.0;
        for j in 0..n {
            let vj = v[j];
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
    if req.seed == 1 {
        let good: Vec<Vec<Complex<f64>>> = found.iter().map(|f| vecs[f.1].clone()).collect();
        *warm = warm_start(&good, n);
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
