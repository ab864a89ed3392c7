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
//! * **Hopf**: `φ_H(σ) = det(2 f_x ⊙ I) = Π_{i<j} (λᵢ + λⱼ)`
//!   ([`crate::continuation::bialternate`]), which changes sign when a complex
//!   pair crosses the imaginary axis whatever happens to the pairing within
//!   the step (a pair that crosses and then collides into two real
//!   eigenvalues is still seen). Its sign comes from the eigenvalues at
//!   every point (for `n = 4` from the characteristic polynomial where that
//!   is unambiguous, [`crate::continuation::Stability::hopf_test_sign`]); a zero whose critical pair is real (`λ, −λ`, a neutral
//!   saddle) is not reported. A Hopf point is then located by Newton on its
//!   defining system ([`crate::continuation::locate_hopf`]) and is `located`
//!   only if that converged, inside the step.
//!
//! **Accounting.** With stability on, every change of the number of unstable
//! eigenvalues between two points must be explained by the sign changes: a
//! real crossing (fold or branch point) changes it by ±1, a Hopf pair by ±2,
//! so with `R` real and `H` Hopf sign changes `|Δn_u| ≤ R + 2H` and
//! `Δn_u ≡ R (mod 2)`. A sub-interval where this fails, or that holds more
//! than one sign change, is bisected in arclength (each half re-corrected)
//! down to `2^-10` of the step; a change still unexplained there is reported
//! as a [`BranchWarning`], never dropped.
//!
//! Each sign change is located by the Illinois (modified regula falsi) method
//! on the (continuous) *value* of the test function, with a bisection
//! safeguard, to `|Δσ| ≤ location_tol`. The bracket ends are the two accepted
//! points themselves (no re-correction); each interior sample is corrected
//! by Newton warm-started from the linear interpolation of the corrected
//! bracket ends. If a sample cannot be corrected, the best bracket end is
//! reported with `located = false` instead of failing the run.

use super::error::{ContinuationError, Result};
use super::bialternate::hopf_test;
use super::hopf::{criticality_of, first_lyapunov_coefficient, locate_hopf, HopfSettings};
use super::linalg::Weights;
use super::derivatives::linearize;
use super::newton::{correct_arclength_from, tangent, Corrected, TangentInfo};
use super::point::{Accuracy, Bifurcation, BifurcationKind, HopfInfo, Point};
use super::precision::{resampled_spectra, NOISE_FACTOR};
use super::problem::{DimAllocator, Problem};
use super::settings::ContinuationSettings;
use super::stability::{im_floor, is_complex, stability_for, Stability};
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

/// Something along a branch that the engine could not verify (attached to
/// the [`Point`] after which it happened and collected in
/// [`crate::continuation::Branch::warnings`]). Non-exhaustive: new checks
/// add variants, so a `match` outside the crate needs a `_` arm.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum BranchWarning {
    /// The number of unstable eigenvalues changed over an arclength interval
    /// by an amount that the sign changes of the test functions there cannot
    /// account for (a real crossing changes it by ±1, a Hopf pair by ±2),
    /// even after bisecting the step down to `width`: a bifurcation may have
    /// been missed (e.g. two pairs crossing together, or an eigenvalue on
    /// the stability threshold).
    UnexplainedStabilityChange {
        /// Index of the point after which the interval lies.
        step: usize,
        /// Arclength at the start of the interval.
        arclength: f64,
        /// Arclength width of the interval.
        width: f64,
        /// Parameter at the ends of the interval.
        p_from: f64,
        /// Parameter at the end of the interval.
        p_to: f64,
        /// Unstable eigenvalues at the start of the interval.
        unstable_before: usize,
        /// Unstable eigenvalues at the end of the interval.
        unstable_after: usize,
    },
    /// A sub-interval of a step could not be corrected during the
    /// bisection of the accounting above, so its stability change is not
    /// verified.
    UnverifiedInterval {
        /// Index of the point after which the interval lies.
        step: usize,
        /// Arclength at the start of the interval.
        arclength: f64,
        /// Arclength width of the interval.
        width: f64,
        /// The correction error.
        reason: String,
    },
    /// A test function changed sign over an interval, but at both ends its
    /// critical factor lies within the rounding level of the computed
    /// eigenvalues, so the sign change is not resolved and no bifurcation is
    /// reported there (for the Hopf test: the smallest `|λᵢ + λⱼ|`, e.g.
    /// `2 |Re λ|` of the weakest complex pair, against `2 · threshold`, the
    /// stability threshold `max(stability_tol, stability_rounding · ε ‖f_x,bal‖_F)`;
    /// see [`crate::continuation::ContinuationSettings::stability_rounding`]).
    /// Whether a bifurcation lies there is not decided in double precision.
    /// The floor is the larger of that threshold and the measured rounding
    /// of the factor: eight times its spread over eight re-evaluations of
    /// `f_x` at points a few `1e-9` of the state along the tangent (a new
    /// rounding pattern of `f_x`, not a move along the branch), which
    /// covers a Jacobian evaluated with more than `ε` relative error.
    ///
    /// Also for the unstable count at a point whose spectrum has a real
    /// part within its measured noise (`kind` Hopf for a non-real such
    /// eigenvalue, Fold for a real one; `value` the largest such `|Re λ|`,
    /// `floor` the noise; the interval is the step ending at the point):
    /// the count keeps the previous point's classification of those
    /// eigenvalues (see [`crate::continuation::Stability::n_unstable`]).
    Precision {
        /// Index of the point after which the interval lies.
        step: usize,
        /// Which test function changed sign.
        kind: BifurcationKind,
        /// Arclength at the start of the interval.
        arclength: f64,
        /// Arclength width of the interval.
        width: f64,
        /// Parameter at the start of the interval.
        p_from: f64,
        /// Parameter at the end of the interval.
        p_to: f64,
        /// The larger of the critical factor's magnitudes at the two ends
        /// (units of `f_x`, 1/time).
        value: f64,
        /// The rounding level it was compared with (same units).
        floor: f64,
    },
    /// A fold or branch-point test function changed sign across a jump,
    /// not a zero: either located to `location_tol` with its value there
    /// still of the size of its values at the ends (more than 100 times its
    /// average slope times the bracket; no bifurcation is reported for it),
    /// or its search stopped (a sample between the ends could not be
    /// corrected) with the best value still at least half the smaller end
    /// value (the bifurcation is reported with `located = false`). The
    /// branch is discontinuous there: the corrector landed on another
    /// branch. The engine retries the step with half the arclength (up to
    /// 6 times); a warning left on a [`crate::continuation::Branch`] means
    /// that did not resolve it.
    BranchJump {
        /// Index of the point after which the jump lies.
        step: usize,
        /// Which test function jumped.
        kind: BifurcationKind,
        /// Arclength of the jump.
        arclength: f64,
        /// Parameter at the start of the step.
        p_from: f64,
        /// Parameter at the end of the step.
        p_to: f64,
    },
}

/// A located sign change is a jump (see [`BranchWarning::BranchJump`]) when
/// its value exceeds this many times the average slope over the interval
/// times the bracket width.
const JUMP_SLOPE_FACTOR: f64 = 100.0;


/// How a sign change of a test function with values `ga`, `gb` at the ends
/// of `[sa, sb]`, searched to `loc`, looks: `Some(true)` a jump (located to
/// the tolerance, its value has not come down: more than
/// [`JUMP_SLOPE_FACTOR`] times the average slope times the bracket),
/// `Some(false)` a search that stopped (a sample between the ends could not
/// be corrected) with its best value still at least half the smaller end
/// value (no progress towards a zero: the samples fall off the branch), `None` a zero.
fn jump_kind<T>(loc: &Located<T>, (sa, ga): (f64, f64), (sb, gb): (f64, f64), tol: f64) -> Option<bool> {
    let slope = (gb - ga).abs() / (sb - sa).abs();
    if loc.located && loc.width > 0.0 && loc.value.abs() > JUMP_SLOPE_FACTOR * slope * loc.width.max(tol) {
        Some(true)
    } else if !loc.located && loc.value.abs() >= 0.5 * ga.abs().min(gb.abs()) {
        Some(false)
    } else {
        None
    }
}

/// Depth of the bisection of a step in the accounting (`2^-10` of the step).
const MAX_BISECTIONS: u32 = 10;

#[derive(Clone)]
struct Sample<N: nalgebra::Dim + super::problem::StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    c: Corrected<N>,
    t: TangentInfo<N>,
    stab: Option<Stability<N>>,
    /// Sign of the Hopf test function ([`Stability::hopf_test_sign`]).
    hs: f64,
}

impl<N: super::problem::StateDim> Sample<N>
where
    DefaultAllocator: DimAllocator<N>,
{
    fn count(&self) -> Option<usize> {
        self.stab.as_ref().map(|s| s.n_unstable)
    }
}

/// Sign changes between two samples: (fold, branch point, Hopf).
fn changes<N: super::problem::StateDim>(a: &Sample<N>, b: &Sample<N>) -> (bool, bool, bool)
where
    DefaultAllocator: DimAllocator<N>,
{
    (a.t.tp * b.t.tp < 0.0, a.t.det_sign != b.t.det_sign, a.stab.is_some() && b.stab.is_some() && a.hs != b.hs)
}

/// `true` if the change of the unstable count from `a` to `b` is accounted
/// for by the sign changes (see the module documentation).
fn explained<N: super::problem::StateDim>(a: &Sample<N>, b: &Sample<N>) -> bool
where
    DefaultAllocator: DimAllocator<N>,
{
    let (Some(ca), Some(cb)) = (a.count(), b.count()) else { return true };
    let (f, bp, h) = changes(a, b);
    let r = f as i64 + bp as i64;
    let du = cb as i64 - ca as i64;
    du.abs() <= r + 2 * h as i64 && (du - r).rem_euclid(2) == 0
}

/// The critical factor of the Hopf test function `Π_{i<j} (λᵢ + λⱼ)`: the
/// smallest `|λᵢ + λⱼ|` (`2 |Re λ|` for a complex pair, `|μᵢ + μⱼ|` for two
/// real eigenvalues), with the eigenvalue (`Im λ > 0`) of the pair when it is
/// complex, `None` when it is a real pair.
fn critical_factor<N: super::problem::StateDim>(ev: &OVector<Complex<f64>, N>) -> (f64, Option<Complex<f64>>)
where
    DefaultAllocator: DimAllocator<N>,
{
    let mut best_c: Option<(f64, Complex<f64>)> = None;
    let mut reals = Vec::new();
    let floor = im_floor(ev);
    for l in ev.iter() {
        if is_complex(l, floor) {
            if l.im > 0.0 {
                let key = 2.0 * l.re.abs();
                if best_c.is_none_or(|(k, _)| key < k) {
                    best_c = Some((key, *l));
                }
            }
        } else {
            reals.push(l.re);
        }
    }
    let mut best_r = f64::INFINITY;
    for i in 0..reals.len() {
        for j in (i + 1)..reals.len() {
            best_r = best_r.min((reals[i] + reals[j]).abs());
        }
    }
    match best_c {
        Some((k, l)) if k <= best_r => (k, Some(l)),
        _ => (best_r, None),
    }
}

/// The eigenvalue with `Im λ > 0` of the critical pair at a zero of the
/// Hopf test function, or `None` if the zero is a real pair `μ, −μ`
/// (neutral saddle).
fn hopf_pair<N: super::problem::StateDim>(ev: &OVector<Complex<f64>, N>) -> Option<Complex<f64>>
where
    DefaultAllocator: DimAllocator<N>,
{
    critical_factor(ev).1
}

/// Located bifurcations and warnings of one step.
pub(crate) type Detected<N> = (Vec<Bifurcation<N>>, Vec<BranchWarning>);

/// Locate all bifurcations between `prev` and `new` (consecutive points),
/// and check that they account for the change of stability between them.
pub(crate) fn detect_between<P: Problem>(
    problem: &P,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
    prev: &Point<P::N>,
    new: &Point<P::N>,
) -> Result<Detected<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let mut out = Vec::new();
    let mut warnings = Vec::new();
    let stab_on = prev.stability.is_some() && new.stability.is_some();
    let hs_of = |st: &Option<Stability<P::N>>| st.as_ref().map(Stability::hopf_test_sign).unwrap_or(0.0);
    let top_fold = prev.tangent_p * new.tangent_p < 0.0;
    let top_bp = prev.bp_test != new.bp_test;
    let top_hopf = stab_on && hs_of(&prev.stability) != hs_of(&new.stability);
    let unstable = |p: &Point<P::N>| p.stability.as_ref().map(|st| st.n_unstable);
    let top_du = unstable(prev) != unstable(new);
    if !top_fold && !top_bp && !top_hopf && !top_du {
        return Ok((out, warnings));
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
        let stab = if s.detect.stability { Some(stability_for(&c.lin.fx, s)?) } else { None };
        let hs = stab.as_ref().map(Stability::hopf_test_sign).unwrap_or(0.0);
        Ok(Sample { c, t, stab, hs })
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
    let finish = |kind: BifurcationKind,
                  loc: Located<Sample<P::N>>,
                  hopf: Option<HopfInfo>,
                  counts: (Option<usize>, Option<usize>)| {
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
        eigenvalues: smp.stab.and_then(|st| st.into_eigenvalues().ok()),
        unstable_before: counts.0,
        unstable_after: counts.1,
        test_value: value,
        hopf,
    }
    };
    let e0 = at_point(prev)?;
    let e1 = at_point(new)?;
    let tol = s.location_tol;

    // Bisect the step where the unstable count is not accounted for, or
    // where an interval holds more than one sign change.
    let mut leaves: Vec<((f64, Sample<P::N>), (f64, Sample<P::N>))> = Vec::new();
    let mut stack = vec![((0.0, e0.clone()), (ds, e1.clone()), 0u32)];
    while let Some(((sa, a), (sb, b), depth)) = stack.pop() {
        let (f, bp, h) = changes(&a, &b);
        let events = f as u32 + bp as u32 + h as u32;
        let ok = explained(&a, &b);
        if (ok && events <= 1) || depth >= MAX_BISECTIONS || (sb - sa) <= 4.0 * tol {
            if !ok {
                warnings.push(BranchWarning::UnexplainedStabilityChange {
                    step: prev.step,
                    arclength: prev.arclength + sa,
                    width: sb - sa,
                    p_from: a.c.p,
                    p_to: b.c.p,
                    unstable_before: a.count().unwrap_or(0),
                    unstable_after: b.count().unwrap_or(0),
                });
            }
            leaves.push(((sa, a), (sb, b)));
            continue;
        }
        let mid = 0.5 * (sa + sb);
        match sample(mid, (sa, &a), (sb, &b)) {
            Ok(m) => {
                // right half first on the stack, so the left is processed first
                stack.push(((mid, m.clone()), (sb, b), depth + 1));
                stack.push(((sa, a), (mid, m), depth + 1));
            }
            Err(e) => {
                if !ok {
                    warnings.push(BranchWarning::UnverifiedInterval {
                        step: prev.step,
                        arclength: prev.arclength + sa,
                        width: sb - sa,
                        reason: e.to_string(),
                    });
                }
                leaves.push(((sa, a), (sb, b)));
            }
        }
    }

    // An endpoint of the bracket as an unlocated estimate (when the sign change
    // of the step's own test function is not seen with the common bordering).
    let endpoint = |g0: f64, s0: Sample<P::N>, g1: f64, s1: Sample<P::N>| {
        if g0.abs() <= g1.abs() {
            Located { sigma: 0.0, value: g0, data: s0, width: ds, located: false }
        } else {
            Located { sigma: ds, value: g1, data: s1, width: ds, located: false }
        }
    };
    let bp_val = |ref_log: f64| {
        move |sm: &Sample<P::N>| {
            if sm.t.det_sign == 0.0 {
                0.0
            } else if ref_log.is_finite() {
                sm.t.det_sign * (sm.t.log_abs_det - ref_log).exp()
            } else {
                sm.t.det_sign * sm.t.log_abs_det.exp()
            }
        }
    };
    let mut fold_seen = false;
    let mut bp_seen = false;
    for ((sa, a), (sb, b)) in leaves {
        let (f, bp, h) = changes(&a, &b);
        let counts = (a.count(), b.count());
        let jump = |kind: BifurcationKind, sigma: f64| BranchWarning::BranchJump {
            step: prev.step,
            kind,
            arclength: prev.arclength + sigma,
            p_from: prev.p,
            p_to: new.p,
        };
        if f && s.detect.fold {
            fold_seen = true;
            let g = |sg: f64, x: (f64, &Sample<P::N>), y: (f64, &Sample<P::N>)| sample(sg, x, y).map(|sm| (sm.t.tp, sm));
            let loc = illinois(g, sa, a.t.tp, a.clone(), sb, b.t.tp, b.clone(), tol);
            let kind = jump_kind(&loc, (sa, a.t.tp), (sb, b.t.tp), tol);
            if kind.is_some() {
                warnings.push(jump(BifurcationKind::Fold, loc.sigma));
            }
            if kind != Some(true) {
                out.push(finish(BifurcationKind::Fold, loc, None, counts));
            }
        }
        if bp && s.detect.branch_point {
            bp_seen = true;
            let val = bp_val(e0.t.log_abs_det);
            let (g0, g1) = (val(&a), val(&b));
            let loc = if g0 * g1 < 0.0 {
                let g = |sg: f64, x: (f64, &Sample<P::N>), y: (f64, &Sample<P::N>)| sample(sg, x, y).map(|sm| (val(&sm), sm));
                illinois(g, sa, g0, a.clone(), sb, g1, b.clone(), tol)
            } else {
                // one end exactly singular: that end is the branch point
                let (sg, gv, d) = if g0 == 0.0 { (sa, g0, a.clone()) } else { (sb, g1, b.clone()) };
                Located { sigma: sg, value: gv, data: d, width: 0.0, located: true }
            };
            let kind = jump_kind(&loc, (sa, g0), (sb, g1), tol);
            if kind.is_some() {
                warnings.push(jump(BifurcationKind::BranchPoint, loc.sigma));
            }
            if kind != Some(true) {
                out.push(finish(BifurcationKind::BranchPoint, loc, None, counts));
            }
        }
        // a Hopf sign change whose critical factor is within its rounding
        // level at both ends is not resolved: a warning, not a bifurcation.
        // The level: twice the stability threshold, or the factor's spread
        // over re-evaluations of f_x some 1e-9 of the state along the
        // tangent (a new rounding pattern, not a move along the branch)
        let factor_floor = |sm: &Sample<P::N>| -> Option<(f64, f64)> {
            let st = sm.stab.as_ref()?;
            let g0 = critical_factor(st.eigenvalues().ok()?).0;
            let spectra = resampled_spectra(problem, s, w, (&sm.c.x, sm.c.p), (&prev.tangent_x, prev.tangent_p), 1e-4 * (sb - sa));
            let floor = spectra.iter().fold(2.0 * st.threshold, |f, ev| f.max(NOISE_FACTOR * (critical_factor(ev).0 - g0).abs()));
            Some((g0, floor))
        };
        let unresolved = if h && s.detect.hopf {
            match (factor_floor(&a), factor_floor(&b)) {
                (Some((va, fa)), Some((vb, fb))) if va <= fa && vb <= fb => Some((va.max(vb), fa.max(fb))),
                _ => None,
            }
        } else {
            None
        };
        if let Some((value, floor)) = unresolved {
            warnings.push(BranchWarning::Precision {
                step: prev.step,
                kind: BifurcationKind::Hopf,
                arclength: prev.arclength + sa,
                width: sb - sa,
                p_from: a.c.p,
                p_to: b.c.p,
                value,
                floor,
            });
        } else if h && s.detect.hopf {
            // φ_H with the sign from the eigenvalues (robust) and the
            // magnitude of det(2 f_x ⊙ I), relative to the step's start.
            let hlog = |sm: &Sample<P::N>| {
                sm.stab.as_ref().and_then(|st| st.eigenvalues().ok()).map(|ev| hopf_test(&sm.c.lin.fx, ev).1).unwrap_or(f64::NEG_INFINITY)
            };
            let ref_log = hlog(&a);
            let val = |sm: &Sample<P::N>| {
                let l = hlog(sm);
                let r = if ref_log.is_finite() { ref_log } else { 0.0 };
                sm.hs * (l - r).exp()
            };
            let g = |sg: f64, x: (f64, &Sample<P::N>), y: (f64, &Sample<P::N>)| sample(sg, x, y).map(|sm| (val(&sm), sm));
            let (ga, gb) = (val(&a), val(&b));
            let loc = if gb == 0.0 || ga == 0.0 {
                // exactly zero at an end (a point on the Hopf point)
                let (sg, d) = if gb == 0.0 { (sb, b.clone()) } else { (sa, a.clone()) };
                Located { sigma: sg, value: 0.0, data: d, width: 0.0, located: true }
            } else {
                illinois(g, sa, ga, a.clone(), sb, gb, b.clone(), tol)
            };
            if let Some(hb) = locate_hopf_in(problem, s, w, prev, loc, (sa, sb)) {
                out.push(finish(BifurcationKind::Hopf, hb.0, Some(hb.1), counts));
            }
        }
    }
    // The step's own test functions changed sign but the common bordering
    // does not show it: report the best end, unlocated.
    if top_fold && s.detect.fold && !fold_seen {
        out.push(finish(BifurcationKind::Fold, endpoint(e0.t.tp, e0.clone(), e1.t.tp, e1.clone()), None, (unstable(prev), unstable(new))));
    }
    if top_bp && s.detect.branch_point && !bp_seen {
        let val = bp_val(e0.t.log_abs_det);
        let (g0, g1) = (val(&e0), val(&e1));
        let mut l = endpoint(g0, e0.clone(), g1, e1.clone());
        if g0 == 0.0 || g1 == 0.0 {
            l.located = true;
            l.width = 0.0;
        }
        out.push(finish(BifurcationKind::BranchPoint, l, None, (unstable(prev), unstable(new))));
    }
    out.sort_by(|a, b| a.arclength.total_cmp(&b.arclength));
    Ok((out, warnings))
}

/// Refine a zero of the Hopf test function located (by Illinois) in the
/// arclength bracket `(sa, sb)` of the step after `prev`: `None` if it is a
/// neutral saddle; otherwise the Newton solution of the defining system
/// (`located` if it converged inside the bracket; else the Illinois point,
/// unlocated) with `ω` and `l1`.
fn locate_hopf_in<P: Problem>(
    problem: &P,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
    prev: &Point<P::N>,
    mut loc: Located<Sample<P::N>>,
    (sa, sb): (f64, f64),
) -> Option<(Located<Sample<P::N>>, HopfInfo)>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let lam = loc.data.stab.as_ref().and_then(|st| hopf_pair(st.eigenvalues().ok()?))?;
    let mut omega = lam.im.abs();
    loc.located = false;
    if let Ok(h) = locate_hopf(problem, &loc.data.c.x, loc.data.c.p, omega, &HopfSettings::default()) {
        let sigma = w.dot(&prev.tangent_x, prev.tangent_p, &(&h.x - &prev.x), h.p - prev.p);
        let margin = 1e-6 * (sb - sa).abs() + 10.0 * s.location_tol;
        let lin = linearize(problem, &h.x, h.p);
        if sigma >= sa - margin && sigma <= sb + margin && lin.is_finite() {
            let t = tangent(&lin, &prev.tangent_x, prev.tangent_p, w).ok();
            let stab = stability_for(&lin.fx, s).ok();
            if let (Some(t), Some(stab)) = (t, stab) {
                let hs = stab.hopf_test_sign();
                loc = Located {
                    sigma,
                    value: 0.0,
                    data: Sample { c: Corrected { iterations: h.iterations, ..Corrected::at(h.x, h.p, lin) }, t, stab: Some(stab), hs },
                    width: h.accuracy,
                    located: true,
                };
                omega = h.omega;
            }
        }
    }
    let l1 = first_lyapunov_coefficient(problem, &loc.data.c.x, loc.data.c.p, omega).ok();
    let criticality = l1.map(criticality_of);
    Some((loc, HopfInfo { omega, l1, criticality }))
}
