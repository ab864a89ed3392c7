//! Test functions and bifurcation location along the arclength.
//!
//! Between two accepted points `z₀` (tangent `τ₀`) and `z₁ = z(Δs)`, the
//! branch is parametrised by `σ ∈ [0, Δs]`: `z(σ)` is the Newton correction of
//! `z₀ + σ τ₀` on the bordered system with the hyperplane `⟨τ₀, z − z₀ − σ τ₀⟩_w = 0`.
//! Test functions:
//!
//! * **fold**: `φ_F(σ) = τ_p(σ)`, the `p`-component of the unit tangent;
//! * **branch point**: `φ_B(σ) = det [[f_x, f_p], [τ₀ᵀ W]]` (same sign as
//!   `det [[f_x, f_p], [τᵀ]]`), evaluated as `sign · exp(ln|det| − ln|det(0)|)` to
//!   avoid overflow for large `n`;
//! * **Hopf**: detected when the number of unstable *non-real* eigenvalues
//!   changes by ±2 while the total number of unstable eigenvalues changes by the
//!   same amount (so a complex pair merging into two real ones and neutral
//!   saddles `λ, −λ` are rejected); located on `φ_H(σ) = Re λ_c(σ)`, with `λ_c` the
//!   eigenvalue with `Im λ > 0` whose imaginary part is closest to the critical
//!   pair's at the bracket ends.
//!
//! Each sign change is located by the Illinois (modified regula falsi) method
//! on the (continuous) *value* of the test function, with a bisection
//! safeguard, to `|Δσ| ≤ location_tol`. The bracket ends are the two accepted
//! points themselves (no re-correction); each interior sample is corrected
//! by Newton warm-started from the linear interpolation of the corrected
//! bracket ends. If a sample cannot be corrected, the best bracket end is
//! reported with `located = false` instead of failing the run.

use super::error::{ContinuationError, Result};
use super::hopf::first_lyapunov_coefficient;
use super::linalg::Weights;
use super::derivatives::linearize;
use super::newton::{correct_arclength_from, tangent, Corrected, TangentInfo};
use super::point::{Accuracy, Bifurcation, BifurcationKind, Criticality, HopfInfo, Point};
use super::problem::{DimAllocator, Problem};
use super::settings::ContinuationSettings;
use super::stability::{is_complex, stability, Stability};
use nalgebra::{Complex, DefaultAllocator, OVector};

/// Outcome of [`illinois`].
pub(crate) struct Located<T> {
    /// Best estimate of the root.
    pub sigma: f64,
    /// Test function there.
    pub value: f64,
    /// Sample data there.
    pub data: T,
    /// Width of the final bracket.
    pub width: f64,
    /// `width <= tol` (or an exact zero was hit).
    pub located: bool,
}

/// Illinois root finder on a bracket `[a, b]` with `g(a) g(b) < 0`, on the
/// *value* of the test function (continuous, so superlinear). `g(c, a, b)`
/// gets the current bracket ends (for a warm start). A failed evaluation
/// ends the search with the best bracket so far (`located = false`) instead
/// of failing the run.
#[allow(clippy::too_many_arguments)]
pub(crate) fn illinois<T, F>(mut g: F, a: f64, ga: f64, ta: T, b: f64, gb: f64, tb: T, tol: f64) -> Located<T>
where
    F: FnMut(f64, (f64, &T), (f64, &T)) -> Result<(f64, T)>,
{
    let (mut a, mut fa, mut b, mut fb) = (a, ga, b, gb);
    let (mut ta, mut tb) = (ta, tb);
    let mut side = 0i32;
    let mut ok = true;
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        if !c.is_finite() || c <= lo || c >= hi {
            c = 0.5 * (a + b);
        }
        let (fc, tc) = match g(c, (a, &ta), (b, &tb)) {
            Ok(v) if !v.0.is_nan() => v,
            _ => {
                ok = false;
                break;
            }
        };
        if fc == 0.0 {
            return Located { sigma: c, value: fc, data: tc, width: 0.0, located: true };
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            tb = tc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            ta = tc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    let width = (b - a).abs();
    let located = ok && width <= tol;
    if fa.abs() < fb.abs() {
        Located { sigma: a, value: fa, data: ta, width, located }
    } else {
        Located { sigma: b, value: fb, data: tb, width, located }
    }
}

#[derive(Clone)]
struct Sample<N: nalgebra::Dim + super::problem::StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    c: Corrected<N>,
    t: TangentInfo<N>,
    stab: Option<Stability<N>>,
}

fn critical_pair<N: super::problem::StateDim>(ev: &OVector<Complex<f64>, N>, omega_ref: Option<f64>) -> Option<Complex<f64>>
where
    DefaultAllocator: DimAllocator<N>,
{
    let mut best: Option<(f64, Complex<f64>)> = None;
    for l in ev.iter() {
        if l.im > 0.0 && is_complex(l) {
            let key = match omega_ref {
                Some(w) => (l.im - w).abs(),
                None => l.re.abs(),
            };
            if best.is_none_or(|(k, _)| key < k) {
                best = Some((key, *l));
            }
        }
    }
    best.map(|(_, l)| l)
}

/// Locate all bifurcations between `prev` and `new` (consecutive points).
pub(crate) fn detect_between<P: Problem>(
    problem: &P,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
    prev: &Point<P::N>,
    new: &Point<P::N>,
) -> Result<Vec<Bifurcation<P::N>>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let mut out = Vec::new();
    let fold = s.detect.fold && prev.tangent_p * new.tangent_p < 0.0;
    let bp = s.detect.branch_point && prev.bp_test != new.bp_test;
    let mut hopf_ref = None;
    if s.detect.hopf {
        if let (Some(s0), Some(s1)) = (&prev.stability, &new.stability) {
            let du = s1.n_unstable as i64 - s0.n_unstable as i64;
            let dc = s1.n_unstable_complex as i64 - s0.n_unstable_complex as i64;
            if dc.abs() == 2 && du == dc {
                if let (Some(l0), Some(l1)) =
                    (critical_pair(&s0.eigenvalues, None), critical_pair(&s1.eigenvalues, None))
                {
                    hopf_ref = Some(0.5 * (l0.im + l1.im));
                }
            }
        }
    }
    if !fold && !bp && hopf_ref.is_none() {
        return Ok(out);
    }
    let ds = new.ds;
    // Test data at a corrected point (no Newton): the bordered matrix uses the
    // tangent of `prev`, as for the hyperplanes of the parametrisation.
    let evaluate = |c: Corrected<P::N>| -> Result<Sample<P::N>> {
        let t = match tangent(&c.lin, &prev.tangent_x, prev.tangent_p, w) {
            Ok(t) => t,
            // Singular bordered matrix: the branch-point test function is 0 here.
            Err(ContinuationError::SingularJacobian { .. }) => TangentInfo {
                tx: prev.tangent_x.clone(),
                tp: prev.tangent_p,
                det_sign: 0.0,
                log_abs_det: f64::NEG_INFINITY,
            },
            Err(e) => return Err(e),
        };
        let stab = if s.detect.stability { Some(stability(&c.lin.fx, s.stability_tol)?) } else { None };
        Ok(Sample { c, t, stab })
    };
    let at_point = |pt: &Point<P::N>| -> Result<Sample<P::N>> {
        let lin = linearize(problem, &pt.x, pt.p);
        if !lin.is_finite() {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian at a branch point" });
        }
        evaluate(Corrected::at(pt.x.clone(), pt.p, lin))
    };
    // z(σ): Newton on the hyperplane through z₀ + σ τ₀, warm-started from the
    // linear interpolation of the corrected bracket ends (much closer to the
    // solution than the predictor next to a nearly singular bordered matrix).
    let sample = |sigma: f64, (sa, ta): (f64, &Sample<P::N>), (sb, tb): (f64, &Sample<P::N>)| -> Result<Sample<P::N>> {
        let lam = if sb != sa { (sigma - sa) / (sb - sa) } else { 0.0 };
        let xs = &ta.c.x + (&tb.c.x - &ta.c.x) * lam;
        let ps = ta.c.p + (tb.c.p - ta.c.p) * lam;
        let corr = |sg: f64| {
            let xp = &prev.x + &prev.tangent_x * sg;
            let pp = prev.p + prev.tangent_p * sg;
            correct_arclength_from(problem, &xs, ps, &xp, pp, &prev.tangent_x, prev.tangent_p, s, w)
        };
        // Exactly at a branch point the bordered matrix is singular: nudge σ
        // by a fraction of the location tolerance.
        let c = match corr(sigma) {
            Err(ContinuationError::SingularJacobian { .. }) => corr(sigma + 0.1 * s.location_tol)?,
            r => r?,
        };
        evaluate(c)
    };
    let unstable = |p: &Point<P::N>| p.stability.as_ref().map(|st| st.n_unstable);
    let finish = |kind: BifurcationKind, loc: Located<Sample<P::N>>, hopf: Option<HopfInfo>| {
        let (sigma, value, smp) = (loc.sigma, loc.value, loc.data);
        // At a branch point the bordered matrix is (nearly) singular and its
        // solve returns the *crossing* direction: use the continued branch's
        // tangent, interpolated between the two points, instead.
        let (tx, tp) = if kind == BifurcationKind::BranchPoint {
            let lam = if ds > 0.0 { (sigma / ds).clamp(0.0, 1.0) } else { 0.0 };
            let tx = &prev.tangent_x * (1.0 - lam) + &new.tangent_x * lam;
            let tp = prev.tangent_p * (1.0 - lam) + new.tangent_p * lam;
            let nrm = w.norm(&tx, tp);
            if nrm.is_finite() && nrm > 0.0 { (tx / nrm, tp / nrm) } else { (prev.tangent_x.clone(), prev.tangent_p) }
        } else {
            (smp.t.tx, smp.t.tp)
        };
        let accuracy = Accuracy { x: loc.width * tx.amax() + smp.c.err_x, p: loc.width * tp.abs() + smp.c.err_p };
        Bifurcation {
        kind,
        located: loc.located && smp.c.converged,
        location_error: loc.width,
        accuracy,
        p: smp.c.p,
        x: smp.c.x,
        tangent_x: tx,
        tangent_p: tp,
        arclength: prev.arclength + sigma,
        step: prev.step,
        eigenvalues: smp.stab.map(|st| st.eigenvalues),
        unstable_before: unstable(prev),
        unstable_after: unstable(new),
        test_value: value,
        hopf,
    }
    };
    let e0 = at_point(prev)?;
    let e1 = at_point(new)?;
    let tol = s.location_tol;
    // An endpoint of the bracket as an unlocated estimate (when the sign change
    // of the step's own test function is not seen with the common bordering).
    let endpoint = |g0: f64, s0: Sample<P::N>, g1: f64, s1: Sample<P::N>| {
        if g0.abs() <= g1.abs() {
            Located { sigma: 0.0, value: g0, data: s0, width: ds, located: false }
        } else {
            Located { sigma: ds, value: g1, data: s1, width: ds, located: false }
        }
    };
    if fold {
        let (g0, g1) = (e0.t.tp, e1.t.tp);
        let g = |sg: f64, a: (f64, &Sample<P::N>), b: (f64, &Sample<P::N>)| sample(sg, a, b).map(|sm| (sm.t.tp, sm));
        let loc = if g0 * g1 < 0.0 {
            illinois(g, 0.0, g0, e0.clone(), ds, g1, e1.clone(), tol)
        } else {
            endpoint(g0, e0.clone(), g1, e1.clone())
        };
        out.push(finish(BifurcationKind::Fold, loc, None));
    }
    if bp {
        let ref_log = e0.t.log_abs_det;
        let val = move |sm: &Sample<P::N>| {
            if sm.t.det_sign == 0.0 {
                0.0
            } else if ref_log.is_finite() {
                sm.t.det_sign * (sm.t.log_abs_det - ref_log).exp()
            } else {
                sm.t.det_sign * sm.t.log_abs_det.exp()
            }
        };
        let (g0, g1) = (val(&e0), val(&e1));
        let loc = if g0 * g1 < 0.0 {
            let g = |sg: f64, a: (f64, &Sample<P::N>), b: (f64, &Sample<P::N>)| sample(sg, a, b).map(|sm| (val(&sm), sm));
            illinois(g, 0.0, g0, e0.clone(), ds, g1, e1.clone(), tol)
        } else if g0 == 0.0 || g1 == 0.0 {
            let mut l = endpoint(g0, e0.clone(), g1, e1.clone());
            l.located = true;
            l.width = 0.0;
            l
        } else {
            endpoint(g0, e0.clone(), g1, e1.clone())
        };
        out.push(finish(BifurcationKind::BranchPoint, loc, None));
    }
    if let Some(wref) = hopf_ref {
        let re_crit = |sm: &Sample<P::N>| {
            sm.stab.as_ref().and_then(|st| critical_pair(&st.eigenvalues, Some(wref))).map(|l| l.re).unwrap_or(f64::NAN)
        };
        let (g0, g1) = (re_crit(&e0), re_crit(&e1));
        if g0 * g1 < 0.0 {
            let g = |sg: f64, a: (f64, &Sample<P::N>), b: (f64, &Sample<P::N>)| sample(sg, a, b).map(|sm| (re_crit(&sm), sm));
            let loc = illinois(g, 0.0, g0, e0, ds, g1, e1, tol);
            let lam = loc.data.stab.as_ref().and_then(|st| critical_pair(&st.eigenvalues, Some(wref)));
            if let Some(lam) = lam {
                let omega = lam.im.abs();
                let l1 = first_lyapunov_coefficient(problem, &loc.data.c.x, loc.data.c.p, omega).ok();
                let criticality = l1.map(|l| {
                    if l.abs() <= 1e-12 {
                        Criticality::Degenerate
                    } else if l < 0.0 {
                        Criticality::Supercritical
                    } else {
                        Criticality::Subcritical
                    }
                });
                let info = HopfInfo { omega, l1, criticality };
                out.push(finish(BifurcationKind::Hopf, loc, Some(info)));
            }
        }
    }
    out.sort_by(|a, b| a.arclength.total_cmp(&b.arclength));
    Ok(out)
}
