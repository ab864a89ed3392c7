//! Branch switching at a simple branch point via the algebraic bifurcation
//! equation (second derivatives from hyper-dual numbers).

use super::derivatives::{linearize, second_derivative};
use super::detection::detect_between;
use super::engine::StartPoint;
use super::error::{ContinuationError, Result};
use super::linalg::Weights;
use super::newton::{correct_arclength, tangent};
use super::point::{Bifurcation, BifurcationKind, Point};
use super::branch_point::null_vectors_with;
use super::problem::{DimAllocator, Problem, StateDim};
use super::solver::BorderedSolver;
use super::stability::stability_for;
use nalgebra::Dim;
use super::settings::ContinuationSettings;
use nalgebra::{DMatrix, DVector, DefaultAllocator, OVector, U1};

/// Which of the two opposite directions `±τ` of the crossing branch to take.
///
/// The crossing tangent `τ` of [`crossing_tangent`] is oriented so that its
/// component of largest magnitude in `z = (x, p)` (Euclidean, unweighted;
/// the first such component on a tie) is positive; [`Side::Positive`]
/// continues along `+τ`, [`Side::Negative`] along `−τ`. This is a
/// convention of the numerics, not of the physics: to pick a side by a
/// property of the new branch (e.g. the sign of a velocity), use
/// [`switch_branch_where`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Along `+τ`.
    Positive,
    /// Along `−τ`.
    Negative,
}

fn smallest_indices(s: &DVector<f64>) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..s.len()).collect();
    idx.sort_by(|&a, &b| s[a].total_cmp(&s[b]));
    idx
}

fn fail(reason: &str) -> ContinuationError {
    ContinuationError::BranchSwitchFailed { reason: reason.to_string() }
}

/// Unit (Euclidean) tangent `τ = (τ_x, τ_p)` of the branch crossing the
/// continued branch at the branch point `bp`.
///
/// At a simple branch point `F_z = [f_x f_p]` (`n × (n+1)`) has a
/// two-dimensional kernel `span{φ₁, φ₂}` and a one-dimensional left kernel
/// `ψ` (both from SVDs). Branch tangents `τ = α φ₁ + β φ₂` solve the
/// algebraic bifurcation equation
///
/// ```text
/// a₁₁ α² + 2 a₁₂ α β + a₂₂ β² = 0,    a_ij = ψᵀ F_zz(φ_i, φ_j),
/// ```
///
/// (`F_zz` exact, from `HyperDual64`). With the eigen-decomposition
/// `[[a₁₁, a₁₂], [a₁₂, a₂₂]] = R diag(μ₁, μ₂) Rᵀ`, `μ₁ μ₂ < 0`, the two roots are
/// `(α, β) = R (√|μ₂|, ±√|μ₁|)`; the one less aligned with the known tangent of
/// `bp` is returned (oriented so its largest component is positive).
pub fn crossing_tangent<P: Problem>(problem: &P, bp: &Bifurcation<P::N>) -> Result<(OVector<f64, P::N>, f64)>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let nd = problem.dim();
    let n = nd.value();
    let lin = linearize(problem, &bp.x, bp.p);
    if !lin.is_finite() {
        return Err(ContinuationError::NonFinite { context: "Jacobian at the branch point" });
    }
    // Kernel of F_z from the SVD of the square padded matrix [F_z; 0].
    let fz = DMatrix::<f64>::from_fn(n + 1, n + 1, |i, j| {
        if i == n {
            0.0
        } else if j == n {
            lin.fp[i]
        } else {
            lin.fx[(i, j)]
        }
    });
    let svd = fz.clone().try_svd(false, true, 1e-15, 10_000).ok_or_else(|| fail("SVD did not converge"))?;
    let vt = svd.v_t.ok_or_else(|| fail("SVD without V"))?;
    let order = smallest_indices(&svd.singular_values);
    if order.len() < 2 {
        return Err(fail("dimension too small"));
    }
    let smax = svd.singular_values.max();
    if n >= 2 && svd.singular_values[order[2]] <= 1e-6 * smax {
        return Err(fail("kernel of [f_x f_p] has dimension > 2 (degenerate branch point)"));
    }
    let phi1 = DVector::from_iterator(n + 1, vt.row(order[0]).iter().copied());
    let phi2 = DVector::from_iterator(n + 1, vt.row(order[1]).iter().copied());
    // Left kernel psi of F_z from the SVD of F_zᵀ ((n+1) × n).
    let fzt = DMatrix::<f64>::from_fn(n + 1, n, |i, j| fz[(j, i)]);
    let svd2 = fzt.try_svd(false, true, 1e-15, 10_000).ok_or_else(|| fail("SVD did not converge"))?;
    let vt2 = svd2.v_t.ok_or_else(|| fail("SVD without V"))?;
    let k = smallest_indices(&svd2.singular_values)[0];
    let psi = DVector::from_iterator(n, vt2.row(k).iter().copied());
    let to_o = |v: &DVector<f64>| {
        let x = OVector::<f64, P::N>::from_iterator_generic(nd, U1, v.iter().take(n).copied());
        (x, v[n])
    };
    let (u1, u1p) = to_o(&phi1);
    let (u2, u2p) = to_o(&phi2);
    let a = |u: (&OVector<f64, P::N>, f64), v: (&OVector<f64, P::N>, f64)| {
        let b = second_derivative(problem, &bp.x, bp.p, u, v);
        b.iter().zip(psi.iter()).map(|(bi, pi)| bi * pi).sum::<f64>()
    };
    let a11 = a((&u1, u1p), (&u1, u1p));
    let a12 = a((&u1, u1p), (&u2, u2p));
    let a22 = a((&u2, u2p), (&u2, u2p));
    let t_old = DVector::from_iterator(n + 1, bp.tangent_x.iter().copied().chain(std::iter::once(bp.tangent_p)));
    let tau = abe_root([a11, a12, a22], &phi1, &phi2, &t_old)?;
    Ok(to_o(&tau))
}

/// The root of the algebraic bifurcation equation
/// `a₁₁ α² + 2 a₁₂ α β + a₂₂ β² = 0` on the kernel basis `φ₁, φ₂` (vectors
/// `(x, p)` of length `n + 1`) less aligned with the continued branch's
/// tangent `t_old`: `τ = α φ₁ + β φ₂`, Euclidean unit length, oriented so that
/// its component of largest magnitude is positive. With the
/// eigen-decomposition `[[a₁₁, a₁₂], [a₁₂, a₂₂]] = R diag(μ₁, μ₂) Rᵀ`,
/// `μ₁ μ₂ < 0`, the two roots are `(α, β) = R (√|μ₂|, ±√|μ₁|)`.
pub(crate) fn abe_root(a: [f64; 3], phi1: &DVector<f64>, phi2: &DVector<f64>, t_old: &DVector<f64>) -> Result<DVector<f64>> {
    let [a11, a12, a22] = a;
    if !(a11.is_finite() && a12.is_finite() && a22.is_finite()) {
        return Err(ContinuationError::NonFinite { context: "second derivatives at the branch point" });
    }
    // Symmetric 2x2 eigen-decomposition.
    let tr = 0.5 * (a11 + a22);
    let d = (0.25 * (a11 - a22).powi(2) + a12 * a12).sqrt();
    let (mu1, mu2) = (tr + d, tr - d);
    let scale = mu1.abs().max(mu2.abs());
    if scale == 0.0 || mu1 * mu2 >= 0.0 && mu1.abs().min(mu2.abs()) > 1e-10 * scale {
        return Err(fail("algebraic bifurcation equation has no pair of distinct real roots"));
    }
    // eigenvector of mu1
    let theta = 0.5 * (2.0 * a12).atan2(a11 - a22);
    let (c, s) = (theta.cos(), theta.sin());
    let y1 = mu2.abs().sqrt();
    let y2 = mu1.abs().sqrt();
    let mut cands = Vec::with_capacity(2);
    for sgn in [1.0, -1.0] {
        let alpha = c * y1 - s * sgn * y2;
        let beta = s * y1 + c * sgn * y2;
        let tau = phi1 * alpha + phi2 * beta;
        let nrm = tau.norm();
        cands.push(tau / nrm);
    }
    let t_old = t_old / t_old.norm();
    let mut tau = if cands[0].dot(&t_old).abs() <= cands[1].dot(&t_old).abs() {
        cands.swap_remove(0)
    } else {
        cands.swap_remove(1)
    };
    let imax = tau.iamax();
    if tau[imax] < 0.0 {
        tau = -tau;
    }
    Ok(tau)
}

/// [`crossing_tangent`] with any [`BorderedSolver`] and no SVD: the null
/// vectors `k` of `f_x` and `ψ` of `f_xᵀ` by bordered inverse iteration
/// ([`null_vectors_with`]), the kernel of `[f_x, f_p]` spanned by `(k, 0)` and
/// `(v, 1)` with `[[f_x, ψ], [kᵀ, 0]] (v, μ) = (−f_p, 0)` (orthonormalised), and
/// the algebraic bifurcation equation with `a_ij = ψᵀ F_zz(φ_i, φ_j)` from
/// [`BorderedSolver::contracted_hessian`] ([`abe_root`]). Only solves with
/// bordered `f_x`: no `n × n` dense matrix with the sparse solver.
pub(crate) fn crossing_tangent_with<P: Problem, B: BorderedSolver<P::N>>(solver: &mut B, problem: &P, bp: &Bifurcation<P::N>) -> Result<(OVector<f64, P::N>, f64)>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let (nd, _) = bp.x.shape_generic();
    let n = nd.value();
    let lin = solver.linearize(problem, &bp.x, bp.p);
    if !B::is_finite(&lin) {
        return Err(ContinuationError::NonFinite { context: "Jacobian at the branch point" });
    }
    let (k, psi) = null_vectors_with(solver, &lin, nd)?;
    let (v, _) = solver.solve(&-B::fp(&lin), 0.0)?;
    let ext = |x: &OVector<f64, P::N>, p: f64| DVector::from_iterator(n + 1, x.iter().copied().chain(std::iter::once(p)));
    let split = |z: &DVector<f64>| (OVector::<f64, P::N>::from_iterator_generic(nd, U1, z.iter().take(n).copied()), z[n]);
    let phi1 = ext(&k, 0.0);
    let phi2 = ext(&v, 1.0);
    let phi2 = &phi2 - &phi1 * phi1.dot(&phi2);
    let nrm = phi2.norm();
    if !(nrm.is_finite() && nrm > 0.0) {
        return Err(fail("kernel of [f_x f_p] not two-dimensional"));
    }
    let phi2 = phi2 / nrm;
    let (u1, u1p) = split(&phi1);
    let (u2, u2p) = split(&phi2);
    let (h1x, h1p) = solver.contracted_hessian(problem, &bp.x, bp.p, &psi, (&u1, u1p));
    let (h2x, h2p) = solver.contracted_hessian(problem, &bp.x, bp.p, &psi, (&u2, u2p));
    let a11 = h1x.dot(&u1) + h1p * u1p;
    let a12 = 0.5 * (h1x.dot(&u2) + h1p * u2p + h2x.dot(&u1) + h2p * u1p);
    let a22 = h2x.dot(&u2) + h2p * u2p;
    let tau = abe_root([a11, a12, a22], &phi1, &phi2, &ext(&bp.tangent_x, bp.tangent_p))?;
    Ok(split(&tau))
}

/// The crossing tangent scaled to `‖τ‖_w = 1` with the sign of `side`, and
/// the acceptance limits of [`switch_branch`]'s first point.
pub(crate) struct Crossing<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    pub tx: OVector<f64, N>,
    pub tp: f64,
    /// Largest angle between the secant `z − z_bp` and `τ`.
    pub max_secant: f64,
    /// Smallest cosine between the new tangent and `τ`.
    pub cos_turn: f64,
}

/// Check that `bp` is a branch point with a tangent and orient the crossing
/// tangent `(tx, tp)` (Euclidean unit, from [`abe_root`]) for `side`.
pub(crate) fn crossing<N: StateDim>(bp: &Bifurcation<N>, (tx, tp): (OVector<f64, N>, f64), side: Side, w: &Weights<N>, settings: &ContinuationSettings) -> Result<Crossing<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    let sg = if side == Side::Positive { 1.0 } else { -1.0 };
    let nrm = w.norm(&tx, tp);
    let (tx, tp) = (tx * (sg / nrm), tp * sg / nrm);
    let onrm = w.norm(&bp.tangent_x, bp.tangent_p);
    if !(onrm.is_finite() && onrm > 0.0) {
        return Err(fail("the branch point carries no tangent of the continued branch"));
    }
    let (ox, op) = (&bp.tangent_x / onrm, bp.tangent_p / onrm);
    let cross_angle = w.dot(&tx, tp, &ox, op).abs().min(1.0).acos();
    if cross_angle < 1e-6 {
        return Err(fail("the crossing tangent is the continued branch's tangent"));
    }
    Ok(Crossing { tx, tp, max_secant: settings.max_angle.min(0.5 * cross_angle), cos_turn: settings.max_angle.cos() })
}

/// The first point on the crossing branch: `at(Δs)` corrects on the
/// hyperplane through `z_bp + Δs τ` (and gives the point's `(x, p)` and
/// tangent through `view`), starting at `Δs = ds` and halving on a failed
/// correction or a point off the crossing branch (the tests of
/// [`switch_branch`]). Returns the accepted point and its `Δs`.
pub(crate) fn first_point<N: StateDim, T>(
    bp: &Bifurcation<N>,
    cr: &Crossing<N>,
    settings: &ContinuationSettings,
    w: &Weights<N>,
    mut at: impl FnMut(f64) -> Result<T>,
    view: impl Fn(&T) -> (&OVector<f64, N>, f64, &OVector<f64, N>, f64),
) -> Result<(T, f64)>
where
    DefaultAllocator: DimAllocator<N>,
{
    let mut ds = settings.ds;
    let mut last_reason = String::from("no step tried");
    loop {
        if ds < settings.ds_min {
            return Err(fail(&format!("no verified start on the crossing branch down to ds_min ({last_reason})")));
        }
        let t = match at(ds) {
            Ok(v) => v,
            Err(
                e @ (ContinuationError::NewtonFailed { .. }
                | ContinuationError::NonFinite { .. }
                | ContinuationError::SingularJacobian { .. }),
            ) => {
                last_reason = e.to_string();
                ds *= 0.5;
                continue;
            }
            Err(e) => return Err(e),
        };
        let (x, p, ttx, ttp) = view(&t);
        let (sx, sp) = (x - &bp.x, p - bp.p);
        let sn = w.norm(&sx, sp);
        let secant_angle = if sn > 0.0 { (w.dot(&sx, sp, &cr.tx, cr.tp) / sn).clamp(-1.0, 1.0).acos() } else { 0.0 };
        let turn = w.dot(ttx, ttp, &cr.tx, cr.tp);
        if !(secant_angle <= cr.max_secant && turn >= cr.cos_turn) {
            last_reason = format!("secant at {secant_angle:.3} rad from the crossing tangent, tangent cosine {turn:.3}");
            ds *= 0.5;
            continue;
        }
        return Ok((t, ds));
    }
}

/// [`ContinuationError::BranchSwitchFailed`] unless `bp` is a branch point.
pub(crate) fn check_branch_point<N: StateDim>(bp: &Bifurcation<N>) -> Result<()>
where
    DefaultAllocator: DimAllocator<N>,
{
    if bp.kind != BifurcationKind::BranchPoint {
        return Err(fail("the bifurcation is not a branch point"));
    }
    Ok(())
}

/// The warning when no point next to the branch point could be computed
/// to monitor the stretch to a start at `Δs = ds`.
pub(crate) fn unverified_start(ds: f64, e: &ContinuationError) -> super::detection::BranchWarning {
    super::detection::BranchWarning::UnverifiedInterval {
        step: 0,
        arclength: -ds,
        width: ds,
        reason: format!("no point on the crossing branch next to the branch point: {e}"),
    }
}

/// The arclength from the branch point where the monitoring of the stretch
/// to a start at `Δs = ds` begins.
pub(crate) fn monitor_from(ds: f64, settings: &ContinuationSettings) -> f64 {
    (1e-4 * ds).max(settings.ds_min).min(0.5 * ds)
}

/// Switch onto the branch crossing at the branch point `bp`.
///
/// Takes the crossing tangent `τ` of [`crossing_tangent`] (sign from `side`),
/// normalised to `‖τ‖_w = 1`, predicts `z = z_bp + Δs τ` and corrects on the
/// bordered system `f(z) = 0`, `⟨τ, z − z_bp − Δs τ⟩_w = 0`, starting with
/// `Δs = ds`. The corrected point is accepted only if it lies on the crossing
/// branch: the secant `z − z_bp` makes an angle with `τ` below both
/// `max_angle` and half the angle between `τ` and the continued branch's
/// tangent at `bp`, and the new tangent turns from `τ` by less than
/// `max_angle`. On a failed correction or a rejected point `Δs` is halved
/// ([`ContinuationError::BranchSwitchFailed`] below `ds_min`).
///
/// The stretch from the branch point to the start is monitored like any
/// step: bifurcations located between `z(10⁻⁴ Δs)` and the start (and
/// warnings) are returned in [`StartPoint::bifurcations`] /
/// [`StartPoint::warnings`] (at negative arclength, the start being at 0)
/// and reported with the first point of
/// [`crate::continuation::Continuation::from_start`].
pub fn switch_branch<P: Problem>(
    problem: &P,
    bp: &Bifurcation<P::N>,
    settings: &ContinuationSettings,
    side: Side,
) -> Result<StartPoint<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    settings.validate()?;
    check_branch_point(bp)?;
    let nd = problem.dim();
    let w = Weights::new(problem.state_weights(), nd, settings.theta)?;
    let cr = crossing(bp, crossing_tangent(problem, bp)?, side, &w, settings)?;
    let (tx, tp) = (&cr.tx, cr.tp);
    // The corrected point at arclength σ on the crossing branch, with its tangent.
    let at = |sigma: f64| -> Result<(super::newton::Corrected<P::N>, super::newton::TangentInfo<P::N>)> {
        let xp = &bp.x + tx * sigma;
        let pp = bp.p + tp * sigma;
        let c = correct_arclength(problem, &xp, pp, tx, tp, settings, &w)?;
        let t = tangent(&c.lin, tx, tp, &w)?;
        Ok((c, t))
    };
    let ((c, t), ds) = first_point(bp, &cr, settings, &w, &at, |(c, t)| (&c.x, c.p, &t.tx, t.tp))?;
    // Monitor the stretch from (just past) the branch point to the start.
    let sigma0 = monitor_from(ds, settings);
    let (bifurcations, warnings) = match at(sigma0) {
        Ok((c0, t0)) => {
            let point = |c: super::newton::Corrected<P::N>, t: super::newton::TangentInfo<P::N>, arclength: f64, step_ds: f64| -> Result<Point<P::N>> {
                let stab = if settings.detect.stability { Some(stability_for(&c.lin.fx, settings)?) } else { None };
                Ok(Point {
                    x: c.x,
                    p: c.p,
                    tangent_x: t.tx,
                    tangent_p: t.tp,
                    arclength,
                    step: 0,
                    ds: step_ds,
                    newton_iterations: c.iterations,
                    bp_test: t.det_sign,
                    stability: stab,
                    bifurcations: Vec::new(),
                    warnings: Vec::new(),
                })
            };
            let first = point(c0, t0, sigma0 - ds, 0.0)?;
            let start = point(c.clone(), t.clone(), 0.0, ds - sigma0)?;
            let (mut b, wn) = detect_between(problem, settings, &w, &first, &start)?;
            for x in &mut b {
                x.step = 0;
            }
            (b, wn)
        }
        Err(e) => (Vec::new(), vec![unverified_start(ds, &e)]),
    };
    Ok(StartPoint { x: c.x, p: c.p, tangent_x: t.tx, tangent_p: t.tp, bifurcations, warnings })
}

/// Switch onto the branch crossing at `bp` on the side whose start point
/// satisfies `accept` (a criterion of the caller, e.g. the sign of a
/// physical observable on the new branch). Both sides are tried with
/// [`switch_branch`]; exactly one must be accepted, else
/// [`ContinuationError::BranchSwitchFailed`] (neither, or both, accepted), or
/// the first switching error. Returns the side taken and its start.
pub fn switch_branch_where<P: Problem, F>(
    problem: &P,
    bp: &Bifurcation<P::N>,
    settings: &ContinuationSettings,
    mut accept: F,
) -> Result<(Side, StartPoint<P::N>)>
where
    DefaultAllocator: DimAllocator<P::N>,
    F: FnMut(&StartPoint<P::N>) -> bool,
{
    let mut chosen = Vec::new();
    for side in [Side::Positive, Side::Negative] {
        let st = switch_branch(problem, bp, settings, side)?;
        if accept(&st) {
            chosen.push((side, st));
        }
    }
    match chosen.len() {
        1 => Ok(chosen.remove(0)),
        0 => Err(fail("neither side of the crossing branch satisfies the criterion")),
        _ => Err(fail("both sides of the crossing branch satisfy the criterion")),
    }
}
