//! Branch switching at a simple branch point via the algebraic bifurcation
//! equation (second derivatives from hyper-dual numbers).

use super::derivatives::{linearize, second_derivative};
use super::engine::StartPoint;
use super::error::{ContinuationError, Result};
use super::linalg::Weights;
use super::newton::{correct_arclength, tangent};
use super::point::{Bifurcation, BifurcationKind};
use super::problem::{DimAllocator, Problem};
use nalgebra::Dim;
use super::settings::ContinuationSettings;
use nalgebra::{DMatrix, DVector, DefaultAllocator, OVector, U1};

/// Which of the two opposite directions `±τ` of the crossing branch to take.
///
/// `τ` is normalised so that its component of largest magnitude (in `z = (x, p)`)
/// is positive; [`Side::Positive`] continues along `+τ`, [`Side::Negative`] along `−τ`.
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
        let tau = &phi1 * alpha + &phi2 * beta;
        let nrm = tau.norm();
        cands.push(tau / nrm);
    }
    let t_old = DVector::from_iterator(n + 1, bp.tangent_x.iter().copied().chain(std::iter::once(bp.tangent_p)));
    let t_old = &t_old / t_old.norm();
    let mut tau = if cands[0].dot(&t_old).abs() <= cands[1].dot(&t_old).abs() {
        cands.swap_remove(0)
    } else {
        cands.swap_remove(1)
    };
    let imax = tau.iamax();
    if tau[imax] < 0.0 {
        tau = -tau;
    }
    Ok(to_o(&tau))
}

/// Switch onto the branch crossing at the branch point `bp`.
///
/// Takes the crossing tangent `τ` of [`crossing_tangent`] (sign from `side`),
/// normalised to `‖τ‖_w = 1`, predicts `z = z_bp + ds τ` and corrects on the
/// bordered system `f(z) = 0`, `⟨τ, z − z_bp − ds τ⟩_w = 0`. Returns a start
/// point (with its tangent) for [`crate::continuation::Continuation::from_start`].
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
    if bp.kind != BifurcationKind::BranchPoint {
        return Err(fail("the bifurcation is not a branch point"));
    }
    let nd = problem.dim();
    let w = Weights::new(problem.state_weights(), nd, settings.theta)?;
    let (tx, tp) = crossing_tangent(problem, bp)?;
    let sg = if side == Side::Positive { 1.0 } else { -1.0 };
    let nrm = w.norm(&tx, tp);
    let (tx, tp) = (tx * (sg / nrm), tp * sg / nrm);
    let ds = settings.ds;
    let xp = &bp.x + &tx * ds;
    let pp = bp.p + tp * ds;
    let c = correct_arclength(problem, &xp, pp, &tx, tp, settings, &w)?;
    let t = tangent(&c.lin, &tx, tp, &w)?;
    Ok(StartPoint { x: c.x, p: c.p, tangent_x: t.tx, tangent_p: t.tp })
}
