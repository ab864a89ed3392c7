//! The few eigenvalues of `f_x` next to the imaginary axis, by shift-invert
//! Arnoldi (restarted, warm-started from the previous point's eigenvectors)
//! on `(f_x − σ I)⁻¹` applied through the sparse LU, and a certificate that the
//! count of unstable eigenvalues is complete.

use super::lu::{BorderedLu, ShiftedLu};
use super::pattern::{uniform, SparseLinearization, SparsityPattern};
use crate::continuation::error::{ContinuationError, Result};
use crate::continuation::linalg::eigenvalues_hqr;
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};
use nalgebra::Complex;

/// The tracked eigenvalues of `f_x` at one point.
///
/// They are the eigenvalues nearest the shift `σ` ([`super::SparseSettings::shift`]):
/// all eigenvalues inside the disc `|λ − σ| < radius` (as far as the Krylov
/// space sees them), sorted by decreasing real part. An eigenvalue counts as
/// unstable when `Re λ >` [`Spectrum::threshold`].
#[derive(Clone, Debug)]
pub struct Spectrum {
    /// Tracked eigenvalues, by decreasing real part; each satisfies
    /// `‖f_x v − λ v‖ ≤ 10⁻⁸ ‖f_x‖₁ ‖v‖` for its computed eigenvector `v`.
    pub eigenvalues: Vec<Complex<f64>>,
    /// Radius of the disc around `σ` inside which every eigenvalue is tracked.
    pub radius: f64,
    /// Number of tracked eigenvalues with `Re λ > threshold`.
    pub n_unstable: usize,
    /// Number of those that are non-real.
    pub n_unstable_complex: usize,
    /// `true` if Gershgorin's theorem (row or column discs of `f_x`; real
    /// intervals when `f_x` is symmetric) confines every eigenvalue with
    /// `Re λ > threshold` to the tracked disc, so that `n_unstable` is
    /// the exact count of unstable eigenvalues of the full matrix.
    pub certified: bool,
    /// The stability threshold on `Re λ`: the larger of `stability_tol` and
    /// `stability_rounding · ε · ‖f_x‖_F` (the settings of
    /// [`crate::continuation::ContinuationSettings`]).
    pub threshold: f64,
}

/// The operator `y = (f_x − σ I)⁻¹ b` of the shift-invert transform.
pub(crate) enum ShiftInvert<'a> {
    /// Through the sparse LU of `f_x − σ I`.
    Shifted(&'a ShiftedLu),
    /// `σ = 0` through the bordered LU of `M = [[f_x, f_p], [cᵀ, d]]` factored
    /// at the same point, with `(τ_x, τ_p) ∝ M⁻¹ e_{n+1}` its tangent
    /// (`f_x τ_x + f_p τ_p = 0`, `τ_p ≠ 0`): with `(a_x, a_p) = M⁻¹ (b, 0)`,
    /// `f_x⁻¹ b = a_x − (a_p / τ_p) τ_x` (no second factorisation).
    Bordered(&'a BorderedLu, &'a [f64], f64),
}

impl ShiftInvert<'_> {
    /// `b ← (f_x − σ I)⁻¹ b`; `ext` is scratch of length `n + 1`.
    fn apply(&self, b: &mut [f64], ext: &mut [f64]) -> Result<()> {
        match self {
            ShiftInvert::Shifted(lu) => lu.solve_in_place(b),
            ShiftInvert::Bordered(lu, tx, tp) => {
                let n = b.len();
                ext[..n].copy_from_slice(b);
                ext[n] = 0.0;
                lu.solve_in_place(ext)?;
                let r = ext[n] / tp;
                for ((bi, ai), ti) in b.iter_mut().zip(&ext[..n]).zip(tx.iter()) {
                    *bi = ai - r * ti;
                }
                Ok(())
            }
        }
    }
}

/// The arithmetic of [`HessenbergLu`]: `f64` for a real shift `μ` (and a
/// real right-hand side), `Complex<f64>` otherwise.
trait HessScalar: Copy + std::ops::Sub<Output = Self> + std::ops::Mul<Output = Self> + std::ops::Div<Output = Self> + std::ops::SubAssign {
    fn real(v: f64) -> Self;
    fn abs2(self) -> f64;
    fn div_real(self, r: f64) -> Self;
}

impl HessScalar for f64 {
    fn real(v: f64) -> Self {
        v
    }
    fn abs2(self) -> f64 {
        self * self
    }
    fn div_real(self, r: f64) -> Self {
        self / r
    }
}

impl HessScalar for Complex<f64> {
    fn real(v: f64) -> Self {
        Complex::new(v, 0.0)
    }
    fn abs2(self) -> f64 {
        self.norm_sqr()
    }
    fn div_real(self, r: f64) -> Self {
        self / r
    }
}

/// The LU factors of `H − μ I` for an upper Hessenberg `H` (`m × m`, column
/// major) by Gaussian elimination with partial pivoting between adjacent
/// rows (`O(m²)`); a zero pivot is replaced by `ε hn` (`hn = max |H_ij|`;
/// inverse iteration at an eigenvalue). Factored once per `μ`, applied to
/// every step of inverse iteration.
struct HessenbergLu<T> {
    m: usize,
    /// `U` in the upper triangle (column major).
    a: Vec<T>,
    /// Rows `k` and `k + 1` were swapped before eliminating column `k`.
    swaps: Vec<bool>,
    /// The multiplier of column `k`.
    mult: Vec<T>,
}

impl<T: HessScalar> HessenbergLu<T> {
    fn new() -> Self {
        HessenbergLu { m: 0, a: Vec::new(), swaps: Vec::new(), mult: Vec::new() }
    }

    fn factor(&mut self, h: &[f64], hn: f64, m: usize, mu: T) {
        self.m = m;
        self.a.clear();
        self.a.extend(h[..m * m].iter().map(|&v| T::real(v)));
        self.swaps.clear();
        self.swaps.resize(m, false);
        self.mult.clear();
        self.mult.resize(m, T::real(0.0));
        let a = &mut self.a;
        for i in 0..m {
            a[i + i * m] -= mu;
        }
        for k in 0..m {
            if k + 1 < m && a[k + 1 + k * m].abs2() > a[k + k * m].abs2() {
                for j in k..m {
                    a.swap(k + j * m, k + 1 + j * m);
                }
                self.swaps[k] = true;
            }
            if a[k + k * m].abs2() == 0.0 {
                a[k + k * m] = T::real(f64::EPSILON * hn);
            }
            if k + 1 < m {
                let l = a[k + 1 + k * m] / a[k + k * m];
                for j in k + 1..m {
                    let t = a[k + j * m];
                    a[k + 1 + j * m] -= l * t;
                }
                self.mult[k] = l;
            }
        }
    }

    /// `rhs ← (H − μ I)⁻¹ rhs`.
    fn solve(&self, rhs: &mut [T]) {
        let (m, a) = (self.m, &self.a);
        for k in 0..m.saturating_sub(1) {
            if self.swaps[k] {
                rhs.swap(k, k + 1);
            }
            let t = rhs[k];
            rhs[k + 1] -= self.mult[k] * t;
        }
        for k in (0..m).rev() {
            let mut acc = rhs[k];
            for j in k + 1..m {
                acc -= a[k + j * m] * rhs[j];
            }
            rhs[k] = acc / a[k + k * m];
        }
    }

    /// Two steps of inverse iteration from the vector of ones: the unit
    /// eigenvector estimate of `H` for the eigenvalue `μ` (`None` if it is not
    /// finite).
    fn inverse_iteration(&mut self, h: &[f64], hn: f64, m: usize, mu: T, norm2: impl Fn(&[T]) -> f64) -> Option<Vec<T>> {
        self.factor(h, hn, m, mu);
        let mut y = vec![T::real(1.0); m];
        for _ in 0..2 {
            self.solve(&mut y);
            let yn = norm2(&y).sqrt();
            if !(yn.is_finite() && yn > 0.0) {
                return None;
            }
            y.iter_mut().for_each(|z| *z = z.div_real(yn));
        }
        Some(y)
    }
}

/// `aᵀ b` with four partial sums.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca.remainder().iter().zip(cb.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Ritz values, unit Ritz vectors and the final Krylov dimension.
type Ritz = (Vec<Complex<f64>>, Vec<Vec<Complex<f64>>>, usize);

/// Relative Ritz residual below which a set that improves by less than 10x
/// per extension is accepted (the eigenpair check of `attempt` is `1e-8`).
const STALL_RESIDUAL: f64 = 5e-9;

/// The `nev` eigenpairs `(μ, y)` of largest `|μ|` of the shift-invert
/// operator by Arnoldi (classical Gram–Schmidt, reorthogonalised once when
/// the first pass loses more than `1 − 1/√2` of the norm) from the start vector `v0`, Krylov dimension `m`
/// (at most `n`). The Ritz values are the eigenvalues of the Hessenberg
/// matrix `H_m` (Francis double-shift QR without accumulated
/// transformations, [`eigenvalues_hqr`]) and the Ritz
/// vectors `V_m s` with `s` from two steps of inverse iteration on `H_m`.
/// While some of the `nev` Ritz pairs have a residual
/// `|h_{m+1,m}| |e_mᵀ s| > tol |μ|`, the same Arnoldi factorisation is
/// extended to `1.25 m` (at least `m + 4`; at most `max_restarts` times; the Krylov space only
/// grows, no information is discarded), unless the largest relative residual
/// is below [`STALL_RESIDUAL`] and shrank by less than 10x (round-off). Returns the Ritz values and unit
/// Ritz vectors.
fn arnoldi(op: &ShiftInvert, n: usize, nev: usize, v0: &[f64], m: usize, tol: f64, max_restarts: usize) -> Option<Ritz> {
    let nev = nev.min(n);
    let mut m = m.clamp(nev.min(n), n);
    let nrm = v0.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(nrm.is_finite() && nrm > 0.0) {
        return None;
    }
    // Krylov basis (columns, one flat vector) and Hessenberg matrix (rows of length `cap`)
    let mut v: Vec<f64> = v0.iter().map(|x| x / nrm).collect();
    let mut hcols: Vec<Vec<f64>> = Vec::new();
    let mut w = vec![0.0; n];
    let mut ext = vec![0.0; n + 1];
    let mut c = Vec::new();
    let mut size = 0;
    let mut beta = 0.0;
    let mut invariant = false;
    let (mut lu_re, mut lu_c) = (HessenbergLu::<f64>::new(), HessenbergLu::<Complex<f64>>::new());
    let mut prev_worst = f64::INFINITY;
    for restart in 0..=max_restarts {
        while size < m && !invariant {
            let j = size;
            w.copy_from_slice(&v[j * n..(j + 1) * n]);
            op.apply(&mut w, &mut ext).ok()?;
            let wn0 = dot(&w, &w).sqrt();
            let mut hc = vec![0.0; j + 2];
            // classical Gram–Schmidt, repeated once unless the first pass kept
            // more than 1/√2 of the norm (Daniel–Gragg–Kaufman–Stewart)
            let mut before = wn0;
            for pass in 0..2 {
                // c = Vᵀ w, w ← w − V c as two matrix–vector products (faer's
                // SIMD kernels)
                let basis = MatRef::from_column_major_slice(&v[..(j + 1) * n], n, j + 1);
                c.clear();
                c.resize(j + 1, 0.0);
                matmul(MatMut::from_column_major_slice_mut(&mut c, j + 1, 1), Accum::Replace, basis.transpose(), MatRef::from_column_major_slice(&w, n, 1), 1.0, Par::Seq);
                matmul(MatMut::from_column_major_slice_mut(&mut w, n, 1), Accum::Add, basis, MatRef::from_column_major_slice(&c, j + 1, 1), -1.0, Par::Seq);
                for (h, ci) in hc.iter_mut().zip(&c) {
                    *h += ci;
                }
                beta = dot(&w, &w).sqrt();
                if pass == 0 && beta > std::f64::consts::FRAC_1_SQRT_2 * before {
                    break;
                }
                before = beta;
            }
            hc[j + 1] = beta;
            hcols.push(hc);
            size = j + 1;
            if !(beta.is_finite() && wn0.is_finite()) {
                return None;
            }
            if beta <= 1e-14 * wn0 {
                // an invariant subspace: its Ritz pairs are exact
                beta = 0.0;
                invariant = true;
                break;
            }
            v.extend(w.iter().map(|x| x / beta));
        }
        let mut h = vec![0.0; size * size];
        for (j, hc) in hcols.iter().enumerate() {
            for (i, &x) in hc.iter().enumerate().take(size) {
                h[i + j * size] = x;
            }
        }
        let hm = nalgebra::DMatrix::from_column_slice(size, size, &h);
        // H is already Hessenberg: Francis QR without accumulating the
        // transformations (only the eigenvalues are needed here)
        let s = eigenvalues_hqr(&hm)?;
        let mut order: Vec<usize> = (0..size).collect();
        order.sort_by(|&a, &b| s[b].norm().total_cmp(&s[a].norm()));
        let k = nev.min(size);
        let hn = h.iter().map(|v| v.abs()).fold(0.0f64, f64::max).max(f64::MIN_POSITIVE);
        let mut vals = Vec::with_capacity(k);
        let mut ys: Vec<Vec<Complex<f64>>> = Vec::with_capacity(k);
        let mut ok = true;
        for &i in order.iter().take(k) {
            let mu = s[i];
            // a real Ritz value has a real Ritz vector: real arithmetic
            let y: Vec<Complex<f64>> = if mu.im == 0.0 {
                let y = lu_re.inverse_iteration(&h, hn, size, mu.re, |y| y.iter().map(|z| z * z).sum())?;
                y.into_iter().map(|z| Complex::new(z, 0.0)).collect()
            } else {
                lu_c.inverse_iteration(&h, hn, size, mu, |y| y.iter().map(|z| z.norm_sqr()).sum())?
            };
            if beta * y[size - 1].norm() > tol * mu.norm() {
                ok = false;
            }
            vals.push(mu);
            ys.push(y);
        }
        // round-off next to a huge |μ| (a shift at an eigenvalue) limits the
        // attainable residual of the others: accept a slowly improving set
        // whose residuals are already below the eigenpair check of `attempt`
        let worst = vals.iter().zip(&ys).map(|(mu, y)| beta * y[size - 1].norm() / mu.norm()).fold(0.0f64, f64::max);
        // a shift at an eigenvalue (`|μ₁| ≫ |μ_k|`): the others are lost in the
        // round-off of `μ₁`, return at once (the caller moves the shift)
        let at_eigenvalue = vals.len() > 1 && vals[0].norm() > 1e8 * vals[vals.len() - 1].norm();
        let stalled = at_eigenvalue || (worst <= STALL_RESIDUAL && worst > 0.1 * prev_worst);
        prev_worst = worst;
        if ok || stalled || restart == max_restarts || invariant || size == n {
            // V y in real arithmetic (the imaginary part only for a complex y),
            // matrix–vector products
            let basis = MatRef::from_column_major_slice(&v[..size * n], n, size);
            let times = |part: &dyn Fn(&Complex<f64>) -> f64, y: &[Complex<f64>]| {
                let yp: Vec<f64> = y.iter().map(part).collect();
                let mut x = vec![0.0; n];
                matmul(MatMut::from_column_major_slice_mut(&mut x, n, 1), Accum::Replace, basis, MatRef::from_column_major_slice(&yp, size, 1), 1.0, Par::Seq);
                x
            };
            let vecs = ys
                .iter()
                .map(|y| {
                    let complex = y.iter().any(|z| z.im != 0.0);
                    let xr = times(&|z| z.re, y);
                    let xi = if complex { times(&|z| z.im, y) } else { Vec::new() };
                    if complex {
                        xr.into_iter().zip(xi).map(|(a, b)| Complex::new(a, b)).collect()
                    } else {
                        xr.into_iter().map(|a| Complex::new(a, 0.0)).collect()
                    }
                })
                .collect();
            return Some((vals, vecs, size));
        }
        m = (m + (m / 4).max(4)).min(n);
    }
    None
}

/// The warm start of the next eigen solve along a branch: the sum of the
/// last eigenvectors and the Krylov dimension they needed.
#[derive(Default)]
pub(crate) struct Warm {
    v: Vec<f64>,
    size: usize,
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
    pub stability_rounding: f64,
    pub seed: u64,
}

/// Default Krylov dimension for `nev` wanted eigenvalues.
fn default_krylov(nev: usize) -> usize {
    2 * nev + 2
}

/// Tracked eigenvalues of `f_x` (values `lin.fx` on `pattern`).
///
/// An eigenvalue very close to the shift makes the others converge slowly
/// relative to it; if fewer than `nev − 1` eigenpairs pass, the solve is
/// repeated with the shift moved by half the distance to the second
/// nearest eigenvalue (at most twice), and the largest set is kept.
///
/// `bordered` is the bordered LU factored at this point with its tangent
/// `(τ_x, τ_p)`, if the caller has it: at `σ = 0` with `|τ_p| > 10⁻⁶ ‖τ_x‖_∞`
/// it applies `f_x⁻¹` ([`ShiftInvert::Bordered`]) and `f_x − σ I` is not
/// factored.
pub(crate) fn rightmost(
    pattern: &SparsityPattern,
    lin: &SparseLinearization,
    shifted: &mut ShiftedLu,
    bordered: Option<(&BorderedLu, &[f64], f64)>,
    req: &EigenRequest,
    warm: &mut Warm,
) -> Result<Spectrum> {
    let want = req.nev.min(pattern.n()).saturating_sub(1).max(1);
    let usable = bordered.filter(|(_, tx, tp)| req.shift == 0.0 && tp.abs() > 1e-6 * tx.iter().fold(0.0f64, |a, v| a.max(v.abs())));
    let mut best = attempt(pattern, lin, shifted, usable, req, req.shift, warm);
    for _ in 0..2 {
        let (sigma, spec) = match &best {
            Ok((sg, sp)) if sp.eigenvalues.len() < want => (*sg, sp),
            _ => break,
        };
        let mut d: Vec<f64> = spec.eigenvalues.iter().map(|l| (l - sigma).norm()).collect();
        d.sort_by(f64::total_cmp);
        let step = 0.5 * d.get(1).copied().unwrap_or(d[0].max(1e-3));
        let again = attempt(pattern, lin, shifted, None, req, sigma + step, warm);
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
    bordered: Option<(&BorderedLu, &[f64], f64)>,
    req: &EigenRequest,
    shift: f64,
    warm: &mut Warm,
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
    while bordered.is_none() {
        match shifted.factor(&lin.fx, sigma) {
            Ok(()) => break,
            Err(ContinuationError::SingularJacobian { .. }) if tries < 3 => {
                tries += 1;
                sigma += 1e-7 * scale * tries as f64;
            }
            Err(e) => return Err(e),
        }
    }
    let op = match bordered {
        Some((lu, tx, tp)) => ShiftInvert::Bordered(lu, tx, tp),
        None => ShiftInvert::Shifted(shifted),
    };
    let nev = req.nev.min(n);
    // warm start from the previous point's eigenvectors (seed 1), else a
    // pseudo-random vector (an independent check of a changed count)
    let v0: Vec<f64> = if req.seed == 1 && warm.v.len() == n {
        warm.v.clone()
    } else {
        let mut seed = req.seed;
        (0..n).map(|_| uniform(&mut seed) - 0.5).collect()
    };
    let m = if req.krylov_dim == 0 { default_krylov(nev) } else { req.krylov_dim };
    // the first pass starts at the dimension the last warm solve needed
    let m = if req.seed == 1 && req.krylov_dim == 0 { m.max(warm.size.saturating_sub(2)) } else { m };
    let (vals, vecs, size) = arnoldi(&op, n, nev, &v0, m, req.tol, req.max_restarts)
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
        let (rn, vn) = eigen_residual(pattern, &lin.fx, v, lam);
        if rn <= 1e-8 * scale * vn {
            found.push((lam, k));
        }
    }
    if found.is_empty() {
        return Err(ContinuationError::EigenFailed { reason: "no eigenpair passed the residual check".into() });
    }
    if req.seed == 1 {
        let good: Vec<Vec<Complex<f64>>> = found.iter().map(|f| vecs[f.1].clone()).collect();
        warm.v = warm_start(&good, n);
        warm.size = size;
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
    let fx_norm = lin.fx.iter().map(|v| v * v).sum::<f64>().sqrt();
    let tol = req.stability_tol.max(req.stability_rounding * f64::EPSILON * fx_norm);
    let n_unstable = lams.iter().filter(|l| l.re > tol).count();
    let n_unstable_complex = lams.iter().filter(|l| l.re > tol && is_complex(l)).count();
    let certified = gershgorin_inside(pattern, &lin.fx, sigma, radius, tol);
    lams.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    Ok((sigma, Spectrum { eigenvalues: lams, radius, n_unstable, n_unstable_complex, certified, threshold: tol }))
}

/// `(‖f_x v − λ v‖, ‖v‖)` (values `fx` on `pattern`), in real arithmetic
/// when `λ` and `v` are real.
fn eigen_residual(pattern: &SparsityPattern, fx: &[f64], v: &[Complex<f64>], lam: Complex<f64>) -> (f64, f64) {
    fn run<T: HessScalar + std::ops::AddAssign>(pattern: &SparsityPattern, fx: &[f64], v: &[T], lam: T) -> (f64, f64) {
        let n = v.len();
        let mut res = vec![T::real(0.0); n];
        let mut vn = 0.0;
        for j in 0..n {
            let vj = v[j];
            vn += vj.abs2();
            for kk in pattern.col_ptr()[j]..pattern.col_ptr()[j + 1] {
                res[pattern.row_idx()[kk]] += vj * T::real(fx[kk]);
            }
            res[j] -= lam * vj;
        }
        (res.iter().map(|c| c.abs2()).sum::<f64>().sqrt(), vn.sqrt())
    }
    if lam.im == 0.0 && v.iter().all(|z| z.im == 0.0) {
        let re: Vec<f64> = v.iter().map(|z| z.re).collect();
        run(pattern, fx, &re, lam.re)
    } else {
        run(pattern, fx, v, lam)
    }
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
