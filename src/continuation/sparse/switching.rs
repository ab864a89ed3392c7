//! Branch switching at a branch point on the sparse path: the dense
//! [`switch_branch`](crate::continuation::switch_branch) with the kernel
//! vectors from bordered sparse LUs instead of SVDs.

use super::driver::SparseContinuation;
use super::solver::SparseSolver;
use super::{SparseProblem, SparseSettings};
use crate::continuation::detection::BranchWarning;
use crate::continuation::error::{ContinuationError, Result};
use crate::continuation::linalg::Weights;
use crate::continuation::newton::{correct_arclength_with, unit_tangent_with};
use crate::continuation::point::Bifurcation;
use crate::continuation::settings::ContinuationSettings;
use crate::continuation::switching::{check_branch_point, crossing, crossing_tangent_with, first_point, monitor_from, unverified_start, Side};
use crate::continuation::StartPoint;
use nalgebra::{DVector, Dyn};
use std::cell::RefCell;

/// Unit (Euclidean) tangent `τ = (τ_x, τ_p)` of the branch crossing the
/// continued branch at the branch point `bp`, on the sparse path: the
/// [`crossing_tangent`](crate::continuation::crossing_tangent) of the dense
/// engine (the algebraic bifurcation equation
/// `a₁₁ α² + 2 a₁₂ α β + a₂₂ β² = 0`, `a_ij = ψᵀ F_zz(φ_i, φ_j)`, the root
/// less aligned with `bp`'s tangent, oriented with its largest component
/// positive) with
///
/// * `k`, `ψ`: the right and left null vectors of `f_x` by two bordered
///   inverse iterations `[[f_x, ψ], [kᵀ, 0]] (k', ·) = (0, 1)` (sparse LU of
///   the once-bordered `f_x`, regular at a simple branch point);
/// * the kernel of `F_z = [f_x, f_p]` spanned by `φ₁ = (k, 0)` and `φ₂ ∝ (v, 1)`,
///   `[[f_x, ψ], [kᵀ, 0]] (v, μ) = (−f_p, 0)` (`μ = 0` at the branch point,
///   where `ψᵀ f_p = 0`), orthonormalised;
/// * `ψᵀ F_zz(φ_i, ·)` from one hyper-dual sweep per colour of the pattern.
///
/// The pattern is the problem's declared one or detected at `bp`.
pub fn crossing_tangent_sparse<P: SparseProblem>(problem: &P, bp: &Bifurcation<Dyn>) -> Result<(DVector<f64>, f64)> {
    check_dims(problem, bp)?;
    let mut solver = SparseSolver::for_problem(problem, &bp.x, bp.p)?;
    crossing_tangent_with(&mut solver, problem, bp)
}

fn check_dims<P: SparseProblem>(problem: &P, bp: &Bifurcation<Dyn>) -> Result<()> {
    let n = problem.dim().0;
    for v in [&bp.x, &bp.tangent_x] {
        if n == 0 || v.nrows() != n {
            return Err(ContinuationError::DimensionMismatch { expected: n.max(1), got: v.nrows() });
        }
    }
    if !bp.p.is_finite() || bp.x.iter().any(|v| !v.is_finite()) {
        return Err(ContinuationError::NonFinite { context: "branch point" });
    }
    Ok(())
}

/// Switch onto the branch crossing at the branch point `bp` (located on the
/// sparse path, or by the dense engine) without dense matrices: the sparse
/// counterpart of [`switch_branch`](crate::continuation::switch_branch),
/// with the same first point and the same checks.
///
/// The crossing tangent `τ` is [`crossing_tangent_sparse`] (sign from
/// `side`), normalised to `‖τ‖_w = 1`; the predictor `z_bp + Δs τ` is
/// corrected on `f(z) = 0`, `⟨τ, z − z_bp − Δs τ⟩_w = 0` by the engine's
/// corrector on the sparse bordered LU, starting with `Δs = ds`. The point
/// is accepted only if it lies on the crossing branch: the secant
/// `z − z_bp` makes an angle with `τ` below both `max_angle` and half the
/// angle between `τ` and the continued branch's tangent at `bp`, and the
/// new tangent turns from `τ` by less than `max_angle`; otherwise `Δs` is
/// halved ([`ContinuationError::BranchSwitchFailed`] below `ds_min`).
///
/// The first step is monitored: from the corrected point at
/// `σ₀ = max(10⁻⁴ Δs, ds_min)` on the crossing branch one step of fixed
/// length `Δs − σ₀` of [`SparseContinuation`] (tracked eigenvalues, test
/// functions, located points) ends next to the start; the bifurcations it
/// finds are returned in [`StartPoint::bifurcations`] at negative arclength
/// (the start at 0), reported with the first point of
/// [`SparseContinuation::from_start`].
pub fn switch_branch_sparse<P: SparseProblem>(
    problem: &P,
    bp: &Bifurcation<Dyn>,
    settings: &ContinuationSettings,
    sparse: &SparseSettings,
    side: Side,
) -> Result<StartPoint<Dyn>> {
    settings.validate()?;
    sparse.validate()?;
    check_branch_point(bp)?;
    check_dims(problem, bp)?;
    let w = Weights::new(problem.state_weights(), Dyn(problem.dim().0), settings.theta)?;
    let mut solver = SparseSolver::for_problem(problem, &bp.x, bp.p)?;
    let cr = crossing(bp, crossing_tangent_with(&mut solver, problem, bp)?, side, &w, settings)?;
    let solver = RefCell::new(solver);
    let at = |sigma: f64| -> Result<(DVector<f64>, f64, DVector<f64>, f64)> {
        let xp = &bp.x + &cr.tx * sigma;
        let pp = bp.p + cr.tp * sigma;
        let mut s = solver.borrow_mut();
        let c = correct_arclength_with(&mut *s, problem, None, &xp, pp, &cr.tx, cr.tp, settings, &w)?;
        let (tx, tp) = unit_tangent_with(&mut *s, &c.lin, &cr.tx, cr.tp, &w)?;
        Ok((c.x, c.p, tx, tp))
    };
    let ((x, p, tx, tp), ds) = first_point(bp, &cr, settings, &w, &at, |(x, p, tx, tp)| (x, *p, tx, *tp))?;
    let sigma0 = monitor_from(ds, settings);
    let (bifurcations, warnings) = match at(sigma0) {
        Ok((x0, p0, tx0, tp0)) => {
            let near = StartPoint { x: x0, p: p0, tangent_x: tx0, tangent_p: tp0, bifurcations: Vec::new(), warnings: Vec::new() };
            monitor(problem, &near, ds - sigma0, sigma0 - ds, settings, sparse)?
        }
        Err(e) => (Vec::new(), vec![unverified_start(ds, &e)]),
    };
    Ok(StartPoint { x, p, tangent_x: tx, tangent_p: tp, bifurcations, warnings })
}

/// One step of fixed length `h` from `near`, its
/// bifurcations shifted by `shift` in arclength and given step 0.
fn monitor<P: SparseProblem>(
    problem: &P,
    near: &StartPoint<Dyn>,
    h: f64,
    shift: f64,
    settings: &ContinuationSettings,
    sparse: &SparseSettings,
) -> Result<(Vec<Bifurcation<Dyn>>, Vec<BranchWarning>)> {
    let s = ContinuationSettings { ds: h, ds_min: h, ds_max: h, max_steps: 1, ..settings.clone() };
    let mut run = SparseContinuation::from_start(problem, near, s, sparse.clone())?;
    let mut bifurcations = Vec::new();
    let mut warnings = Vec::new();
    while let Some(pt) = run.next_point() {
        let pt = pt?;
        warnings.extend(pt.warnings);
        for mut b in pt.bifurcations {
            b.arclength += shift;
            b.step = 0;
            bifurcations.push(b);
        }
    }
    Ok((bifurcations, warnings))
}
