//! Hopf points: location by Newton on the defining system
//! ([`locate_hopf`]) and the first Lyapunov coefficient (Kuznetsov's formula,
//! [`first_lyapunov_coefficient`]).

use super::derivatives::{complex_second_derivative, complex_third_derivative, linearize, second_derivative};
use super::error::{ContinuationError, Result};
use super::linalg::Lu;
use super::point::Criticality;
use super::problem::{DimAllocator, Problem, StateDim};
use nalgebra::{Complex, DMatrix, DVector, DefaultAllocator, Dim, OVector, U1};

/// Relative tolerance of the check that `±iω` are eigenvalues of `f_x`:
/// `σ_min(f_x − iωI) ≤ HOPF_EIGEN_TOL · (‖f_x‖_F + ω)`.
pub const HOPF_EIGEN_TOL: f64 = 1e-6;

/// The rounding allowance of the Hopf eigenvector equations' residual in
/// units of `ε (‖f_x‖_F + ω) ‖q‖_∞` (see [`locate_hopf`]'s convergence test).
const HOPF_FLOOR_ROUNDING: f64 = 64.0;

/// Largest relative update accepted as the round-off floor of the Hopf
/// defining system when its eigenvector equations are at their rounding level.
const HOPF_FLOOR_UPDATE_MAX: f64 = 1e-6;

/// `A − iωI` as a complex matrix.
fn shifted<N: StateDim>(a: &nalgebra::OMatrix<f64, N, N>, omega: f64) -> DMatrix<Complex<f64>>
where
    DefaultAllocator: DimAllocator<N>,
{
    let n = a.nrows();
    DMatrix::from_fn(n, n, |i, j| Complex::new(a[(i, j)], if i == j { -omega } else { 0.0 }))
}

/// `(σ_min(A − iωI) / (‖A‖_F + ω), unit right singular vector)`.
fn eigen_residual<N: StateDim>(a: &nalgebra::OMatrix<f64, N, N>, omega: f64) -> Result<(f64, DVector<Complex<f64>>)>
where
    DefaultAllocator: DimAllocator<N>,
{
    let m = shifted(a, omega);
    let scale = a.norm() + omega;
    let (v, smin) = null_vector(m)?;
    Ok((if scale > 0.0 { smin / scale } else { f64::INFINITY }, v))
}

pub(crate) fn null_vector(m: DMatrix<Complex<f64>>) -> Result<(DVector<Complex<f64>>, f64)> {
    let n = m.nrows();
    let svd = m.try_svd(false, true, 1e-15, 10_000).ok_or_else(|| ContinuationError::EigenFailed {
        reason: "SVD for the Hopf eigenvectors did not converge".into(),
    })?;
    let vt = svd.v_t.ok_or_else(|| ContinuationError::EigenFailed { reason: "SVD without V".into() })?;
    let k = (0..n)
        .min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]))
        .ok_or_else(|| ContinuationError::EigenFailed { reason: "empty matrix".into() })?;
    // v_t = Vᴴ, so the right singular vector is the conjugate of row k.
    Ok((DVector::from_iterator(n, vt.row(k).iter().map(|c| c.conj())), svd.singular_values[k]))
}

/// First Lyapunov coefficient `l1` at a Hopf point `(x, p)` with critical
/// eigenvalues `±iω`, `ω > 0`, in Kuznetsov's normalisation
/// (*Elements of Applied Bifurcation Theory*, 3rd ed., eq. (3.20)):
///
/// ```text
/// l1 = Re[ ⟨p, C(q,q,q̄)⟩ − 2 ⟨p, B(q, A⁻¹ B(q,q̄))⟩ + ⟨p, B(q̄, (2iω I − A)⁻¹ B(q,q))⟩ ] / (2ω),
/// A q = iω q,   Aᵀ p = −iω p,   ⟨q, q⟩ = 1,   ⟨p, q⟩ = 1,   ⟨u, v⟩ = Σ ūᵢ vᵢ,
/// ```
///
/// with `A = f_x`, `B` and `C` the second and third derivatives of `f` in `x`
/// (exact, hyper-dual numbers, complex arguments by multilinearity). The
/// eigenvectors are normalised by `⟨q, q⟩ = 1` and `⟨p, q⟩ = 1`; `l1` scales
/// with `1/|q|²`, so other normalisations give other (positive) multiples.
/// `l1 < 0`: supercritical; `l1 > 0`: subcritical. With this normalisation
/// the normal form `x' = μx − ωy + σ x (x²+y²)`, `y' = ωx + μy + σ y (x²+y²)`
/// has `l1 = 2σ/ω` (`q = (1, −i)/√2`).
///
/// Errors: [`ContinuationError::InvalidSettings`] if `ω ≤ 0` or not finite,
/// [`ContinuationError::NotAHopfPoint`] if `iω` is not an eigenvalue of `A`
/// to the relative tolerance [`HOPF_EIGEN_TOL`]
/// (`σ_min(A − iωI) > HOPF_EIGEN_TOL · (‖A‖_F + ω)`),
/// [`ContinuationError::SingularJacobian`] if `A` or `2iωI − A` is singular,
/// [`ContinuationError::EigenFailed`] if the eigenvector SVD fails.
pub fn first_lyapunov_coefficient<P: Problem>(problem: &P, x: &OVector<f64, P::N>, p: f64, omega: f64) -> Result<f64>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    check_omega(omega)?;
    let nd = problem.dim();
    let n = x.nrows();
    let lin = linearize(problem, x, p);
    if !lin.is_finite() {
        return Err(ContinuationError::NonFinite { context: "Jacobian at the Hopf point" });
    }
    let a = DMatrix::<f64>::from_fn(n, n, |i, j| lin.fx[(i, j)]);
    let iw = Complex::new(0.0, omega);
    let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| Complex::from(a[(i, j)]) - if i == j { iw } else { Complex::from(0.0) });
    let mt = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| Complex::from(a[(j, i)]) + if i == j { iw } else { Complex::from(0.0) });
    let (q, smin) = null_vector(m)?;
    let residual = smin / (a.norm() + omega);
    if !(residual <= HOPF_EIGEN_TOL) {
        return Err(ContinuationError::NotAHopfPoint { omega, residual });
    }
    let (pv, _) = null_vector(mt)?;
    let lu = Lu::new(lin.fx.clone(), "f_x at the Hopf point")?;
    let m2 = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
        (if i == j { Complex::new(0.0, 2.0 * omega) } else { Complex::from(0.0) }) - Complex::from(a[(i, j)])
    });
    let m2 = m2.lu();
    let to_o = |v: &DVector<Complex<f64>>| OVector::<Complex<f64>, P::N>::from_iterator_generic(nd, U1, v.iter().copied());
    lyapunov_from_eigenvectors(
        problem,
        x,
        p,
        omega,
        to_o(&q),
        to_o(&pv),
        |r| Ok(lu.solve(r)),
        |r| {
            let rd = DVector::from_iterator(n, r.iter().copied());
            m2.solve(&rd).map(|h| to_o(&h)).ok_or(ContinuationError::SingularJacobian { context: "2iωI − A at the Hopf point" })
        },
    )
}

/// Kuznetsov's formula for `l1` (see [`first_lyapunov_coefficient`]) from
/// the eigenvectors `A q = iω q`, `Aᵀ p = −iω p` (any scaling; normalised
/// here to `⟨q, q⟩ = 1`, `⟨p, q⟩ = 1`) and the two solves it needs:
/// `solve_a(r) = A⁻¹ r` and `solve_2iw(r) = (2iω I − A)⁻¹ r`. Shared by the
/// dense engine and the sparse path, which differ only in how these are
/// obtained.
#[allow(clippy::too_many_arguments)]
pub(crate) fn lyapunov_from_eigenvectors<P: Problem>(
    problem: &P,
    x: &OVector<f64, P::N>,
    p: f64,
    omega: f64,
    mut q: OVector<Complex<f64>, P::N>,
    mut pv: OVector<Complex<f64>, P::N>,
    solve_a: impl Fn(&OVector<f64, P::N>) -> Result<OVector<f64, P::N>>,
    solve_2iw: impl Fn(&OVector<Complex<f64>, P::N>) -> Result<OVector<Complex<f64>, P::N>>,
) -> Result<f64>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let qn = q.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
    q /= Complex::from(qn);
    let dot = |a: &OVector<Complex<f64>, P::N>, b: &OVector<Complex<f64>, P::N>| -> Complex<f64> { a.iter().zip(b.iter()).map(|(u, v)| u.conj() * v).sum() };
    let c = dot(&pv, &q);
    if c.norm() == 0.0 || !c.re.is_finite() {
        return Err(ContinuationError::SingularJacobian { context: "⟨p, q⟩ = 0 at the Hopf point" });
    }
    pv /= c.conj();
    let qb = q.map(|c| c.conj());
    // h11 = A⁻¹ B(q, q̄)  (real)
    let bqqb = complex_second_derivative(problem, x, p, &q, &qb);
    let h11 = solve_a(&bqqb.map(|c| c.re))?.map(Complex::from);
    let b_q_h11 = complex_second_derivative(problem, x, p, &q, &h11);
    // h20 = (2iω I − A)⁻¹ B(q, q)
    let h20 = solve_2iw(&complex_second_derivative(problem, x, p, &q, &q))?;
    let b_qb_h20 = complex_second_derivative(problem, x, p, &qb, &h20);
    let cqqqb = complex_third_derivative(problem, x, p, &q, &q, &qb);
    let val = dot(&pv, &cqqqb) - dot(&pv, &b_q_h11) * 2.0 + dot(&pv, &b_qb_h20);
    let l1 = val.re / (2.0 * omega);
    if !l1.is_finite() {
        return Err(ContinuationError::NonFinite { context: "first Lyapunov coefficient" });
    }
    Ok(l1)
}

/// `ω` must be finite and `> 0`, else [`ContinuationError::InvalidSettings`]
/// (field `"omega"`).
pub(crate) fn check_omega(omega: f64) -> Result<()> {
    if !omega.is_finite() || omega <= 0.0 {
        return Err(ContinuationError::InvalidSettings { field: "omega", reason: "must be finite and > 0".into() });
    }
    Ok(())
}

/// The criticality of a Hopf point from `l1`: degenerate for `|l1| ≤ 1e-12`.
pub(crate) fn criticality_of(l1: f64) -> Criticality {
    if l1.abs() <= 1e-12 {
        Criticality::Degenerate
    } else if l1 < 0.0 {
        Criticality::Supercritical
    } else {
        Criticality::Subcritical
    }
}

/// The unknowns `(x, p, ω, u, v)` of Newton on the Hopf defining system
/// (dense and sparse), updated in place by [`HopfStep::apply`].
pub(crate) struct HopfStep<'a> {
    pub x: &'a mut [f64],
    pub p: &'a mut f64,
    pub omega: &'a mut f64,
    pub u: &'a mut [f64],
    pub v: &'a mut [f64],
}

impl HopfStep<'_> {
    /// Add the Newton update `dy` (ordered `x, p, ω, u, v`) of iteration `k`:
    /// `Some(‖Δ(x, p)‖_∞)` once converged ([`hopf_newton_converged`]), errors
    /// ([`ContinuationError::HopfLocationFailed`]) on a non-finite update or
    /// when `ω` leaves `(0, ∞)`.
    pub(crate) fn apply(self, settings: &HopfSettings, k: usize, dy: &[f64], prev_update: &mut f64) -> Result<Option<f64>> {
        self.apply_with_floor(settings, k, dy, prev_update, false)
    }

    /// [`HopfStep::apply`], with `at_floor`: the residual of the defining
    /// system's eigenvector equations is at its rounding level (then a
    /// stalled iteration counts as converged at any update size: see
    /// [`hopf_newton_converged`]).
    pub(crate) fn apply_with_floor(self, settings: &HopfSettings, k: usize, dy: &[f64], prev_update: &mut f64, at_floor: bool) -> Result<Option<f64>> {
        let fail = |reason: &str| ContinuationError::HopfLocationFailed { reason: reason.to_string() };
        let n = self.x.len();
        if dy.iter().any(|t| !t.is_finite()) {
            return Err(fail("non-finite Newton update"));
        }
        let amax = |s: &[f64]| s.iter().fold(0.0f64, |a, t| a.max(t.abs()));
        let (dxp, dw, dq) = (amax(&dy[..=n]), dy[n + 1].abs(), amax(&dy[n + 2..]));
        for i in 0..n {
            self.x[i] += dy[i];
            self.u[i] += dy[n + 2 + i];
            self.v[i] += dy[2 * n + 2 + i];
        }
        *self.p += dy[n];
        *self.omega += dy[n + 1];
        let omega = *self.omega;
        if !(omega > 0.0) || !omega.is_finite() {
            return Err(fail("the frequency left (0, inf) (a Bogdanov-Takens point or no Hopf point nearby)"));
        }
        let size = amax(self.x).max(self.p.abs());
        // the previous update's size in (x, p), bounded by its relative size
        let prev_dxp = *prev_update * (1.0 + size);
        Ok(match hopf_newton_converged(settings, k, (dxp, dw, dq), size, omega, prev_update, at_floor) {
            Converged::No => None,
            Converged::Tolerance => Some(dxp),
            // at the floor the updates are the rounding's jitter, the error
            // several times it (measured up to 5x beside a fast pair)
            Converged::Floor => Some(HOPF_FLOOR_FACTOR * dxp.max(prev_dxp)),
        })
    }
}

/// The convergence test of Newton on the Hopf defining system (dense and
/// sparse): with the last updates `(‖Δ(x, p)‖_∞, |Δω|, ‖Δq‖_∞)`, `size =
/// ‖(x, p)‖_∞` and `scale = 1 + size`, converged when `‖Δ(x, p)‖_∞ ≤ tol scale`,
/// `|Δω| ≤ tol ω`, `‖Δq‖_∞ ≤ tol`, or when the relative update stopped
/// shrinking (by 2x) from iteration 3 on at the round-off floor: below
/// `10³ tol`, or at any size when `at_floor` (the eigenvector equations'
/// residual is at its rounding level, `64 ε (‖f_x‖_F + ω) ‖q‖_∞`: with a
/// fast pair of size `W` beside the Hopf pair, the rounding of `f_x q` is
/// `ε W` and the updates of `ω` and `p` stay at `ε W` over the pair's own
/// sensitivities, far above `tol`),
/// as long as that relative update is below [`HOPF_FLOOR_UPDATE_MAX`]; the
/// accuracy is then [`HOPF_FLOOR_FACTOR`] times the larger of the last two updates.
#[allow(clippy::too_many_arguments)]
fn hopf_newton_converged(settings: &HopfSettings, k: usize, (dxp, dw, dq): (f64, f64, f64), size: f64, omega: f64, prev_update: &mut f64, at_floor: bool) -> Converged {
    let scale = 1.0 + size;
    let update = (dxp / scale).max(dw / omega).max(dq);
    let done = dxp <= settings.tol * scale && dw <= settings.tol * omega && dq <= settings.tol;
    let stalled = k >= 3 && update > 0.5 * *prev_update;
    *prev_update = update;
    if done || (stalled && update <= 1e3 * settings.tol) {
        Converged::Tolerance
    } else if stalled && at_floor && update <= HOPF_FLOOR_UPDATE_MAX {
        Converged::Floor
    } else {
        Converged::No
    }
}

/// Outcome of [`hopf_newton_converged`].
enum Converged {
    /// Not yet.
    No,
    /// The update tests, or a stall below `10³ tol`: the last update is the accuracy.
    Tolerance,
    /// A stall at the eigenvector equations' rounding level: the accuracy is
    /// [`HOPF_FLOOR_FACTOR`] times the larger of the last two updates.
    Floor,
}

/// The accuracy of a Hopf point located at the round-off floor, in units
/// of the larger of the last two updates.
const HOPF_FLOOR_FACTOR: f64 = 8.0;

/// Settings of [`locate_hopf`] (plain struct + `Default` + `validate()`).
#[derive(Clone, Debug, PartialEq)]
pub struct HopfSettings {
    /// Convergence: the last Newton update satisfies
    /// `‖Δ(x, p)‖_∞ ≤ tol (1 + ‖(x, p)‖_∞)`, `|Δω| ≤ tol ω` and `‖Δq‖_∞ ≤ tol`.
    pub tol: f64,
    /// Maximum Newton iterations.
    pub max_iter: usize,
}

impl Default for HopfSettings {
    fn default() -> Self {
        HopfSettings { tol: 1e-12, max_iter: 20 }
    }
}

impl HopfSettings {
    /// `0 < tol < 1` (finite) and `max_iter ≥ 1`, else
    /// [`ContinuationError::InvalidSettings`].
    pub fn validate(&self) -> Result<()> {
        if !(self.tol > 0.0 && self.tol < 1.0) {
            return Err(ContinuationError::InvalidSettings { field: "tol", reason: "must lie in (0, 1)".into() });
        }
        if self.max_iter == 0 {
            return Err(ContinuationError::InvalidSettings { field: "max_iter", reason: "must be >= 1".into() });
        }
        Ok(())
    }
}

/// A Hopf point located by [`locate_hopf`].
#[derive(Clone, Debug)]
pub struct HopfPoint<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// State.
    pub x: OVector<f64, N>,
    /// Parameter.
    pub p: f64,
    /// Frequency `ω > 0`: `f_x q = iω q`.
    pub omega: f64,
    /// Eigenvector `q` of `iω`, normalised by `⟨c, q⟩ = 1` with `c` the
    /// initial (unit) eigenvector.
    pub eigenvector: OVector<Complex<f64>, N>,
    /// Newton iterations used.
    pub iterations: usize,
    /// `‖Δ(x, p)‖_∞` of the last Newton update (quadratic convergence: the
    /// error of `(x, p)` is far below it); at the round-off floor of the
    /// system (eigenvector equations at their rounding level, updates no
    /// longer shrinking), 8 times the larger of the last two updates.
    pub accuracy: f64,
}

/// Locate a Hopf point by Newton's method on the defining system in the
/// unknowns `(x, p, ω, u, v)`, `q = u + iv`:
///
/// ```text
/// f(x, p) = 0,
/// f_x(x, p) u + ω v = 0,      f_x(x, p) v − ω u = 0,     (f_x q = iω q)
/// Re⟨c, q⟩ = 1,               Im⟨c, q⟩ = 0,
/// ```
///
/// `3n + 2` equations, regular at a simple Hopf point (a pair `±iω`, `ω > 0`,
/// crossing transversally, no other eigenvalue on the imaginary axis). The
/// derivatives of `f_x q` in `(x, p)` are exact (hyper-dual numbers). Started
/// from `(x0, p0)` and `ω0` (e.g. the imaginary part of the critical pair at
/// a point near the Hopf point), with `q`, `c` the singular vector of
/// `f_x − iω0 I` for its smallest singular value.
///
/// Errors: [`ContinuationError::InvalidSettings`] (settings, `ω0 ≤ 0`),
/// [`ContinuationError::NonFinite`], [`ContinuationError::HopfLocationFailed`]
/// if Newton does not converge in `max_iter` iterations, the system is
/// singular, or `ω` leaves `(0, ∞)` (e.g. at a Bogdanov–Takens point).
pub fn locate_hopf<P: Problem>(
    problem: &P,
    x0: &OVector<f64, P::N>,
    p0: f64,
    omega0: f64,
    settings: &HopfSettings,
) -> Result<HopfPoint<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    settings.validate()?;
    check_omega(omega0)?;
    let nd = problem.dim();
    let n = nd.value();
    if x0.nrows() != n {
        return Err(ContinuationError::DimensionMismatch { expected: n, got: x0.nrows() });
    }
    let fail = |reason: &str| ContinuationError::HopfLocationFailed { reason: reason.to_string() };
    let lin0 = linearize(problem, x0, p0);
    if !lin0.is_finite() || !p0.is_finite() {
        return Err(ContinuationError::NonFinite { context: "residual or Jacobian at the Hopf start" });
    }
    let (_, q0) = eigen_residual(&lin0.fx, omega0)?;
    let cr: DVector<f64> = q0.map(|c| c.re);
    let ci: DVector<f64> = q0.map(|c| c.im);
    let mut x = x0.clone();
    let mut p = p0;
    let mut omega = omega0;
    // ⟨c, q0⟩ = |q0|² = 1
    let mut u = cr.clone();
    let mut v = ci.clone();
    let to_o = |d: &DVector<f64>| OVector::<f64, P::N>::from_iterator_generic(nd, U1, d.iter().copied());
    let m = 3 * n + 2;
    let mut prev_update = f64::INFINITY;
    for k in 1..=settings.max_iter {
        let lin = linearize(problem, &x, p);
        if !lin.is_finite() {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian during Hopf location" });
        }
        let a = DMatrix::<f64>::from_fn(n, n, |i, j| lin.fx[(i, j)]);
        let (uo, vo) = (to_o(&u), to_o(&v));
        let au = &a * &u;
        let av = &a * &v;
        let mut g = DVector::<f64>::zeros(m);
        let mut jm = DMatrix::<f64>::zeros(m, m);
        for i in 0..n {
            g[i] = lin.f[i];
            g[n + i] = au[i] + omega * v[i];
            g[2 * n + i] = av[i] - omega * u[i];
            for j in 0..n {
                jm[(i, j)] = a[(i, j)];
                jm[(n + i, n + 2 + j)] = a[(i, j)];
                jm[(2 * n + i, 2 * n + 2 + j)] = a[(i, j)];
            }
            jm[(i, n)] = lin.fp[i];
            jm[(n + i, n + 1)] = v[i];
            jm[(2 * n + i, n + 1)] = -u[i];
            jm[(n + i, 2 * n + 2 + i)] = omega;
            jm[(2 * n + i, n + 2 + i)] = -omega;
            jm[(3 * n, n + 2 + i)] = cr[i];
            jm[(3 * n, 2 * n + 2 + i)] = ci[i];
            jm[(3 * n + 1, n + 2 + i)] = -ci[i];
            jm[(3 * n + 1, 2 * n + 2 + i)] = cr[i];
        }
        g[3 * n] = cr.dot(&u) + ci.dot(&v) - 1.0;
        g[3 * n + 1] = cr.dot(&v) - ci.dot(&u);
        // the eigenvector equations at their rounding level (see hopf_newton_converged)
        let q_size = u.amax().max(v.amax());
        let eig_residual = g.rows(n, 2 * n).amax();
        let at_floor = eig_residual <= HOPF_FLOOR_ROUNDING * f64::EPSILON * (a.norm() + omega) * q_size;
        // d(f_x u)/dz_k = B(u, e_k) in the extended space z = (x, p).
        let mut e = OVector::<f64, P::N>::zeros_generic(nd, U1);
        for kk in 0..=n {
            let (dir, dp) = if kk < n {
                e[kk] = 1.0;
                (&e, 0.0)
            } else {
                (&e, 1.0)
            };
            let bu = second_derivative(problem, &x, p, (&uo, 0.0), (dir, dp));
            let bv = second_derivative(problem, &x, p, (&vo, 0.0), (dir, dp));
            if kk < n {
                e[kk] = 0.0;
            }
            for i in 0..n {
                jm[(n + i, kk)] = bu[i];
                jm[(2 * n + i, kk)] = bv[i];
            }
        }
        if g.iter().chain(jm.iter()).any(|t| !t.is_finite()) {
            return Err(ContinuationError::NonFinite { context: "Hopf defining system" });
        }
        let dy = jm.lu().solve(&(-g)).ok_or_else(|| fail("singular Jacobian of the defining system"))?;
        let step = HopfStep { x: x.as_mut_slice(), p: &mut p, omega: &mut omega, u: u.as_mut_slice(), v: v.as_mut_slice() };
        if let Some(dxp) = step.apply_with_floor(settings, k, dy.as_slice(), &mut prev_update, at_floor)? {
            let q = OVector::<Complex<f64>, P::N>::from_iterator_generic(nd, U1, (0..n).map(|i| Complex::new(u[i], v[i])));
            return Ok(HopfPoint { x, p, omega, eigenvector: q, iterations: k, accuracy: dxp });
        }
    }
    Err(fail("Newton on the defining system did not converge"))
}
