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
//! with a bisection safeguard, to `|Δσ| ≤ location_tol`.

use super::error::{ContinuationError, Result};
use super::hopf::first_lyapunov_coefficient;
use super::linalg::Weights;
use super::newton::{correct_arclength, tangent, Corrected, TangentInfo};
use super::point::{Bifurcation, BifurcationKind, Criticality, HopfInfo, Point};
use super::problem::{DimAllocator, Problem};
use super::settings::ContinuationSettings;
use super::stability::{is_complex, stability, Stability};
use nalgebra::{Complex, DefaultAllocator, OVector};

/// Illinois root finder on a bracket `[a, b]` with `g(a) g(b) < 0`.
/// Returns `(σ*, g(σ*), data(σ*))` with `|σ* − root| ≲ tol`.
pub(crate) fn illinois<T, F>(mut g: F, a: f64, ga: f64, ta: T, b: f64, gb: f64, tb: T, tol: f64) -> Result<(f64, f64, T)>
where
    F: FnMut(f64) -> Result<(f64, T)>,
{
    let (mut a, mut fa, mut b, mut fb) = (a, ga, b, gb);
    let (mut ta, mut tb) = (ta, tb);
    let mut side = 0i32;
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        if !c.is_finite() || c <= lo || c >= hi {
            c = 0.5 * (a + b);
        }
        let (fc, tc) = g(c)?;
        if fc == 0.0 {
            return Ok((c, fc, tc));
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
    if fa.abs() < fb.abs() {
        Ok((a, fa, ta))
    } else {
        Ok((b, fb, tb))
    }
}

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
    let sample = |sigma: f64| -> Result<Sample<P::N>> {
        let corr = |sg: f64| {
            let xp = &prev.x + &prev.tangent_x * sg;
            let pp = prev.p + prev.tangent_p * sg;
            correct_arclength(problem, &xp, pp, &prev.tangent_x, prev.tangent_p, s, w)
        };
        // Exactly at a branch point the bordered matrix is singular: nudge σ
        // by a fraction of the location tolerance.
        let c = match corr(sigma) {
            Err(ContinuationError::SingularJacobian { .. }) => corr(sigma + 0.1 * s.location_tol)?,
            r => r?,
        };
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
    let unstable = |p: &Point<P::N>| p.stability.as_ref().map(|st| st.n_unstable);
    let finish = |kind: BifurcationKind, sigma: f64, value: f64, smp: Sample<P::N>, hopf: Option<HopfInfo>| Bifurcation {
        kind,
        p: smp.c.p,
        x: smp.c.x,
        tangent_x: smp.t.tx,
        tangent_p: smp.t.tp,
        arclength: prev.arclength + sigma,
        step: prev.step,
        eigenvalues: smp.stab.map(|st| st.eigenvalues),
        unstable_before: unstable(prev),
        unstable_after: unstable(new),
        test_value: value,
        hopf,
    };
    if fold {
        let g = |sg: f64| sample(sg).map(|sm| (sm.t.tp, sm));
        let (g0, s0) = g(0.0)?;
        let (g1, s1) = g(ds)?;
        if g0 * g1 < 0.0 {
            let (sig, val, smp) = illinois(g, 0.0, g0, s0, ds, g1, s1, s.location_tol)?;
            out.push(finish(BifurcationKind::Fold, sig, val, smp, None));
        }
    }
    if bp {
        let s0 = sample(0.0)?;
        let ref_log = s0.t.log_abs_det;
        let val = |sm: &Sample<P::N>| if sm.t.det_sign == 0.0 { 0.0 } else { sm.t.det_sign * (sm.t.log_abs_det - ref_log).exp() };
        let g0 = val(&s0);
        let s1 = sample(ds)?;
        let g1 = val(&s1);
        if g0 * g1 < 0.0 {
            let g = |sg: f64| sample(sg).map(|sm| (val(&sm), sm));
            let (sig, v, smp) = illinois(g, 0.0, g0, s0, ds, g1, s1, s.location_tol)?;
            out.push(finish(BifurcationKind::BranchPoint, sig, v, smp, None));
        }
    }
    if let Some(wref) = hopf_ref {
        let re_crit = |sm: &Sample<P::N>| {
            sm.stab.as_ref().and_then(|st| critical_pair(&st.eigenvalues, Some(wref))).map(|l| l.re).unwrap_or(f64::NAN)
        };
        let s0 = sample(0.0)?;
        let s1 = sample(ds)?;
        let (g0, g1) = (re_crit(&s0), re_crit(&s1));
        if g0 * g1 < 0.0 {
            let g = |sg: f64| sample(sg).map(|sm| (re_crit(&sm), sm));
            let (sig, v, smp) = illinois(g, 0.0, g0, s0, ds, g1, s1, s.location_tol)?;
            let lam = smp.stab.as_ref().and_then(|st| critical_pair(&st.eigenvalues, Some(wref)));
            if let Some(lam) = lam {
                let omega = lam.im.abs();
                let l1 = first_lyapunov_coefficient(problem, &smp.c.x, smp.c.p, omega).ok();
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
                out.push(finish(BifurcationKind::Hopf, sig, v, smp, Some(info)));
            }
        }
    }
    out.sort_by(|a, b| a.arclength.total_cmp(&b.arclength));
    Ok(out)
}
