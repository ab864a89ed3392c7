//! The pseudo-arclength continuation driver (predictor–corrector with
//! adaptive step), exposed as an iterator.

use super::derivatives::linearize;
use super::detection::{detect_between, BranchWarning};
use super::precision::count_at_noise_level;
use super::error::{ContinuationError, Result};
use super::linalg::Weights;
use super::newton::{correct_arclength, correct_fixed_p, residual_ok, tangent, Corrected, TangentInfo};
use super::fold::refine_fold_with;
use super::solver::DenseSolver;
use super::point::{Bifurcation, BifurcationKind, Branch, Point, StopReason};
use super::problem::{DimAllocator, Problem, StateDim};
use super::settings::{ContinuationSettings, ParameterMap, StepControl};
use super::stability::stability_for;
use super::derivatives::Linearization;
use nalgebra::{allocator::Allocator, DefaultAllocator, OVector};

/// Jump guard: a step is rejected (and halved) when the secant's angles with
/// the old and the new tangent add up to more than `JUMP_ANGLE_SUM` times the
/// angle between the tangents plus `JUMP_ANGLE_SLACK · max_angle` (on a
/// smooth branch the sum equals the tangents' angle to third order in the
/// step; a landing on a nearly parallel neighbour branch doubles it).
const JUMP_ANGLE_SUM: f64 = 1.5;
/// See [`JUMP_ANGLE_SUM`].
const JUMP_ANGLE_SLACK: f64 = 0.1;
/// A step whose events do not account for its change of the unstable count
/// is retried with half the step up to this many times (the step shrinks by
/// up to `2^-6`) before it is accepted with its warnings.
const MAX_EVENT_REFINEMENTS: u32 = 6;

/// The problem as the engine sees it under the settings' [`ParameterMap`]:
/// `g(x, q) = f(x, p(q))` with `p(q) = q` or `p(q) = e^q`.
pub(crate) struct Mapped<'a, P> {
    inner: &'a P,
    map: ParameterMap,
}

impl<P: Problem> Mapped<'_, P> {
    /// `p(q)`.
    #[inline]
    fn to_p(&self, q: f64) -> f64 {
        match self.map {
            ParameterMap::Linear => q,
            ParameterMap::Log => q.exp(),
        }
    }
    /// `q(p)`.
    #[inline]
    fn to_q(&self, p: f64) -> f64 {
        match self.map {
            ParameterMap::Linear => p,
            ParameterMap::Log => p.ln(),
        }
    }
    /// `dp/dq` at `q`.
    #[inline]
    fn dp_dq(&self, q: f64) -> f64 {
        match self.map {
            ParameterMap::Linear => 1.0,
            ParameterMap::Log => q.exp(),
        }
    }
}

impl<P: Problem> Problem for Mapped<'_, P> {
    type N = P::N;
    fn dim(&self) -> P::N {
        self.inner.dim()
    }
    fn residual<D: super::problem::DualScalar>(&self, x: &OVector<D, P::N>, q: D) -> OVector<D, P::N>
    where
        DefaultAllocator: Allocator<P::N>,
    {
        match self.map {
            ParameterMap::Linear => self.inner.residual(x, q),
            ParameterMap::Log => self.inner.residual(x, q.exp()),
        }
    }
    #[inline]
    fn linearize(&self, x: &OVector<f64, P::N>, q: f64) -> Linearization<P::N>
    where
        DefaultAllocator: DimAllocator<P::N>,
    {
        match self.map {
            ParameterMap::Linear => self.inner.linearize(x, q),
            ParameterMap::Log => {
                let p = q.exp();
                let mut lin = self.inner.linearize(x, p);
                lin.fp *= p;
                lin
            }
        }
    }
    fn validate(&self, x: &OVector<f64, P::N>, q: f64) -> std::result::Result<(), String>
    where
        DefaultAllocator: Allocator<P::N>,
    {
        self.inner.validate(x, self.to_p(q))
    }
    fn state_weights(&self) -> Option<OVector<f64, P::N>>
    where
        DefaultAllocator: Allocator<P::N>,
    {
        self.inner.state_weights()
    }
    fn name(&self) -> &str {
        self.inner.name()
    }
}

/// A point on a branch together with a tangent, from which a continuation can
/// start without correction at fixed `p` (e.g. the output of
/// [`crate::continuation::switch_branch`]).
#[derive(Clone, Debug)]
pub struct StartPoint<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// State (must pass the residual test: `‖f(x, p)‖_∞ ≤ residual_tol · ‖f‖_ref`,
    /// see [`crate::continuation::ContinuationSettings::residual_tol`]).
    pub x: OVector<f64, N>,
    /// Parameter.
    pub p: f64,
    /// State part of the direction to continue in.
    pub tangent_x: OVector<f64, N>,
    /// Parameter part of the direction to continue in.
    pub tangent_p: f64,
    /// Bifurcations already located between where this start came from and
    /// the start itself (for [`crate::continuation::switch_branch`]: between
    /// the branch point and the start, at negative arclength); reported with
    /// the first point of the run.
    pub bifurcations: Vec<crate::continuation::Bifurcation<N>>,
    /// Warnings for the same stretch (see [`crate::continuation::BranchWarning`]).
    pub warnings: Vec<crate::continuation::BranchWarning>,
}

impl<N: StateDim> StartPoint<N>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// A start at `(x, p)` in the direction `(tangent_x, tangent_p)`, with no
    /// prior bifurcations or warnings.
    pub fn new(x: OVector<f64, N>, p: f64, tangent_x: OVector<f64, N>, tangent_p: f64) -> Self {
        StartPoint { x, p, tangent_x, tangent_p, bifurcations: Vec::new(), warnings: Vec::new() }
    }
}

/// Pseudo-arclength continuation of `f(x, p) = 0`, one point per
/// [`Iterator::next`] call.
///
/// Each step, from the last point `z₀ = (x₀, p₀)` with unit tangent `τ₀`:
///
/// 1. predictor `z_pred = z₀ + Δs τ₀`;
/// 2. corrector on the bordered system `f(z) = 0, ⟨τ₀, z − z_pred⟩_w = 0`
///    (Jacobian `[[f_x, f_p], [τ₀ᵀ W]]`): the chord iteration with the
///    Jacobian of the predictor (only `f64` residuals per update; the
///    Jacobian refreshed where the updates shrink by less than 4x; a fresh
///    linearisation at the accepted point), accepted by Newton's criterion;
///    on any difficulty full Newton from the predictor. The step control
///    below counts the chord's `m` updates as the `1 + ⌈log₂ m⌉` Newton
///    iterations they stand for;
/// 3. new tangent from `[[f_x, f_p], [τ₀ᵀ W]] τ = (0, 1)`, normalised, so that
///    `⟨τ₀, τ⟩_w > 0`;
/// 4. step control: on Newton failure, if the angle `acos⟨τ₀, τ⟩_w`
///    exceeds `max_angle`, or if the secant `z − z₀` makes an angle larger
///    than `max_angle` with `τ₀` or with `τ`, or if those two angles add up
///    to more than `1.5 acos⟨τ₀, τ⟩_w + 0.1 max_angle` (the corrector jumped
///    to another branch: parallel tangents, oblique secant; or a nearly
///    parallel neighbour branch), `Δs` is halved and the step retried
///    ([`ContinuationError::StepCollapsed`] below `ds_min`). An accepted
///    step sets the next one by [`crate::continuation::StepControl`]: with
///    `Iterations` (default) after an easy correction (≤ 3 iterations)
///    `Δs ← min(step_growth Δs, ds_max)`, after a hard one (≥ 70 % of
///    `newton_max_iter`) `Δs ← Δs / 2`; with `Contraction` from the
///    corrector's contraction `θ` (its second update over its first,
///    `∝ Δs²` at the predictor) and the branch's curvature (the tangent
///    angle `α`, `∝ Δs`), as Deuflhard's and AUTO's controls do:
///    `Δs ← Δs · r`, `r = min(step_growth, sqrt(contraction_target / θ),
///    (max_angle / 2) / α)`, at least `1/2`; `r = 1/2` after a hard
///    correction; clamped to `[ds_min, ds_max]`;
/// 5. stability (eigenvalues of `f_x`) and the test functions
///    (see [`crate::continuation::detection`]) are evaluated, and every sign
///    change between `z₀` and `z` is located to `location_tol` in arclength.
///    A bifurcation whose location fails (a correction next to a nearly
///    singular bordered Jacobian does not converge) is still reported, with
///    [`crate::continuation::Bifurcation::located`] `= false` and the bracket
///    width; the run goes on. A Newton failure in a regular step only halves
///    the step; the run ends only when `Δs < ds_min`.
///
/// With [`ParameterMap::Log`] all of this runs in `(x, q = ln p)` (the
/// arclength, `Δs` and the tangents are those of `(x, q)`); every yielded
/// point and bifurcation is in `p`, with the unit tangent in `(x, p)`.
///
/// The first item is the corrected start point. The iterator ends after
/// `max_steps` steps, after the first point outside `[p_min, p_max]`, or after
/// yielding an error.
pub struct Continuation<'a, P: Problem>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    problem: Mapped<'a, P>,
    settings: ContinuationSettings,
    weights: Weights<P::N>,
    last: Option<Point<P::N>>,
    pending: Option<Point<P::N>>,
    ds: f64,
    steps: usize,
    stop: Option<StopReason>,
    done: bool,
    /// Bifurcations and warnings of a [`StartPoint`], attached to the first item.
    start_extras: Option<(Vec<Bifurcation<P::N>>, Vec<super::detection::BranchWarning>)>,
}

fn check_dims<N: StateDim>(n: N, v: &OVector<f64, N>) -> Result<()>
where
    DefaultAllocator: DimAllocator<N>,
{
    if n.value() == 0 {
        return Err(ContinuationError::DimensionMismatch { expected: 1, got: 0 });
    }
    if v.nrows() != n.value() {
        return Err(ContinuationError::DimensionMismatch { expected: n.value(), got: v.nrows() });
    }
    Ok(())
}

impl<'a, P: Problem> Continuation<'a, P>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    /// Start from a guess `(x0, p0)`: validate the settings, correct `x0` by
    /// Newton at fixed `p = p0` (errors: [`ContinuationError::NonFinite`] for a
    /// NaN/inf start, [`ContinuationError::SingularJacobian`] if `f_x` is
    /// singular, [`ContinuationError::StartOffBranch`] if Newton fails or moves
    /// farther than `max_start_correction`), and take the initial tangent
    /// `τ ∝ (−f_x⁻¹ f_p, 1)` with the sign of `τ_p` given by `direction`.
    pub fn new(problem: &'a P, x0: &OVector<f64, P::N>, p0: f64, settings: ContinuationSettings) -> Result<Self> {
        settings.validate()?;
        let nd = problem.dim();
        check_dims(nd, x0)?;
        if !p0.is_finite() || x0.iter().any(|v| !v.is_finite()) {
            return Err(ContinuationError::NonFinite { context: "start point" });
        }
        if p0 < settings.p_min || p0 > settings.p_max {
            return Err(ContinuationError::InvalidSettings {
                field: "p_min/p_max",
                reason: format!("start parameter {p0} lies outside [p_min, p_max]"),
            });
        }
        check_log_start(&settings, p0)?;
        let problem = Mapped { inner: problem, map: settings.parameter_map };
        let p0 = problem.to_q(p0);
        let weights = Weights::new(problem.state_weights(), nd, settings.theta)?;
        let c = match correct_fixed_p(&problem, x0, p0, &settings, &weights) {
            Ok(c) => c,
            Err(ContinuationError::NewtonFailed { residual, .. }) => {
                return Err(ContinuationError::StartOffBranch { p: problem.to_p(p0), residual })
            }
            Err(e) => return Err(e),
        };
        let moved = weights.norm(&(&c.x - x0), 0.0);
        if moved > settings.max_start_correction {
            let residual = linearize(&problem, x0, p0).f.amax();
            return Err(ContinuationError::StartOffBranch { p: problem.to_p(p0), residual });
        }
        let zero = OVector::<f64, P::N>::zeros_generic(nd, nalgebra::U1);
        let sign = settings.direction.sign();
        let mut t = tangent(&c.lin, &zero, 1.0, &weights)?;
        t.tx *= sign;
        t.tp *= sign;
        t.det_sign *= sign;
        Self::started(problem, settings, weights, c, t)
    }

    /// Start from a point already on the branch with a given direction
    /// (no correction at fixed `p`; `direction` in the settings is ignored).
    /// Fails with [`ContinuationError::StartOffBranch`] if
    /// the start fails the residual test (`‖f(x, p)‖_∞ > residual_tol · ‖f‖_ref`).
    pub fn from_start(problem: &'a P, start: &StartPoint<P::N>, settings: ContinuationSettings) -> Result<Self> {
        settings.validate()?;
        let nd = problem.dim();
        check_dims(nd, &start.x)?;
        check_dims(nd, &start.tangent_x)?;
        if !start.p.is_finite()
            || !start.tangent_p.is_finite()
            || start.x.iter().chain(start.tangent_x.iter()).any(|v| !v.is_finite())
        {
            return Err(ContinuationError::NonFinite { context: "start point" });
        }
        check_log_start(&settings, start.p)?;
        let problem = Mapped { inner: problem, map: settings.parameter_map };
        let q = problem.to_q(start.p);
        let weights = Weights::new(problem.state_weights(), nd, settings.theta)?;
        let lin = linearize(&problem, &start.x, q);
        if !lin.is_finite() {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian at the start" });
        }
        if !residual_ok(&lin, &start.x, q, &settings) {
            return Err(ContinuationError::StartOffBranch { p: start.p, residual: lin.f.amax() });
        }
        let t = tangent(&lin, &start.tangent_x, start.tangent_p / problem.dp_dq(q), &weights)?;
        let c = Corrected::at(start.x.clone(), q, lin);
        let mut me = Self::started(problem, settings, weights, c, t)?;
        me.start_extras = Some((start.bifurcations.clone(), start.warnings.clone()));
        Ok(me)
    }

    /// The run whose first item is the start point `c` with tangent `t`.
    fn started(problem: Mapped<'a, P>, settings: ContinuationSettings, weights: Weights<P::N>, c: Corrected<P::N>, t: TangentInfo<P::N>) -> Result<Self> {
        let mut me = Continuation {
            problem,
            ds: settings.ds,
            settings,
            weights,
            last: None,
            pending: None,
            steps: 0,
            stop: None,
            done: false,
            start_extras: None,
        };
        let pt = me.make_point(c, t.tx, t.tp, t.det_sign, 0.0, 0, 0.0)?;
        me.pending = Some(pt);
        Ok(me)
    }

    #[allow(clippy::too_many_arguments)]
    fn make_point(
        &self,
        c: Corrected<P::N>,
        tx: OVector<f64, P::N>,
        tp: f64,
        det_sign: f64,
        arclength: f64,
        step: usize,
        ds: f64,
    ) -> Result<Point<P::N>> {
        self.problem.validate(&c.x, c.p).map_err(ContinuationError::Domain)?;
        let stab = if self.settings.detect.stability {
            Some(stability_for(&c.lin.fx, &self.settings)?)
        } else {
            None
        };
        Ok(Point {
            x: c.x,
            p: c.p,
            tangent_x: tx,
            tangent_p: tp,
            arclength,
            step,
            ds,
            newton_iterations: c.iterations,
            bp_test: det_sign,
            stability: stab,
            bifurcations: Vec::new(),
            warnings: Vec::new(),
        })
    }

    /// Refine a bracketed fold on the minimally augmented system
    /// ([`refine_fold_with`], dense), with the eigenvalues at the new point.
    fn refine_fold(&self, b: &mut Bifurcation<P::N>, ds: f64) {
        let (s, w) = (&self.settings, &self.weights);
        if let Some(lin) = refine_fold_with(&mut DenseSolver::new(), &self.problem, b, ds, s, w) {
            if b.eigenvalues.is_some() {
                b.eigenvalues = stability_for(&lin.fx, s).ok().and_then(|st| st.into_eigenvalues().ok());
            }
        }
    }

    /// The point at the first requested value ([`ContinuationSettings::user_values`])
    /// in `(p(prev), p(c)]`, by Newton at fixed `p` from the interpolation
    /// between `prev` and `c`, with its tangent and its arclength from
    /// `prev`; `None` if there is none or its correction fails or lands
    /// farther than the step from the interpolation.
    fn user_point(&self, prev: &Point<P::N>, c: &Corrected<P::N>, ds: f64) -> Option<(Corrected<P::N>, TangentInfo<P::N>, f64)> {
        let (s, w) = (&self.settings, &self.weights);
        // in p, with a point already at a requested value read as exactly that value
        let (p0, p1) = (self.external_p(prev.p), self.external_p(c.p));
        let crossed = |v: f64| if p1 > p0 { v > p0 && v <= p1 } else { v < p0 && v >= p1 };
        let v = s.user_values.iter().copied().filter(|&v| crossed(v)).min_by(|a, b| (a - p0).abs().total_cmp(&(b - p0).abs()))?;
        let q = self.problem.to_q(v);
        let frac = (q - prev.p) / (c.p - prev.p);
        if !frac.is_finite() {
            return None;
        }
        let guess = &prev.x + (&c.x - &prev.x) * frac;
        let cu = correct_fixed_p(&self.problem, &guess, q, s, w).ok()?;
        if w.norm(&(&cu.x - &guess), 0.0) > ds {
            return None;
        }
        let tu = tangent(&cu.lin, &prev.tangent_x, prev.tangent_p, w).ok()?;
        let dsu = w.norm(&(&cu.x - &prev.x), q - prev.p);
        Some((cu, tu, dsu))
    }

    /// `p(q)`, exactly a requested value where `q = q(v)`.
    fn external_p(&self, q: f64) -> f64 {
        let p = self.problem.to_p(q);
        if self.problem.map != ParameterMap::Linear {
            if let Some(&v) = self.settings.user_values.iter().find(|&&v| self.problem.to_q(v) == q) {
                return v;
            }
        }
        p
    }

    /// A unit tangent `(t_x, t_q)` in the continued variable as the unit
    /// tangent in `(x, p)` (the same for [`ParameterMap::Linear`]).
    fn external_tangent(&self, q: f64, tx: OVector<f64, P::N>, tq: f64) -> (OVector<f64, P::N>, f64) {
        if self.problem.map == ParameterMap::Linear {
            return (tx, tq);
        }
        let tp = tq * self.problem.dp_dq(q);
        let nrm = self.weights.norm(&tx, tp);
        if nrm > 0.0 && nrm.is_finite() {
            (tx / nrm, tp / nrm)
        } else {
            (tx, tp)
        }
    }

    /// A point of the run in `p` (the engine works in `q = q(p)`).
    fn external(&self, mut pt: Point<P::N>) -> Point<P::N> {
        if self.problem.map == ParameterMap::Linear {
            return pt;
        }
        let q = pt.p;
        let (tx, tp) = self.external_tangent(q, pt.tangent_x, pt.tangent_p);
        pt.p = self.external_p(q);
        pt.tangent_x = tx;
        pt.tangent_p = tp;
        for w in pt.warnings.iter_mut() {
            match w {
                BranchWarning::UnexplainedStabilityChange { p_from, p_to, .. }
                | BranchWarning::Precision { p_from, p_to, .. }
                | BranchWarning::BranchJump { p_from, p_to, .. } => {
                    *p_from = self.problem.to_p(*p_from);
                    *p_to = self.problem.to_p(*p_to);
                }
                BranchWarning::UnverifiedInterval { .. } => {}
            }
        }
        for b in pt.bifurcations.iter_mut() {
            let q = b.p;
            let (tx, tp) = self.external_tangent(q, std::mem::replace(&mut b.tangent_x, pt.tangent_x.clone()), b.tangent_p);
            let dpdq = self.problem.dp_dq(q);
            b.p = self.problem.to_p(q);
            b.tangent_x = tx;
            b.tangent_p = tp;
            b.accuracy.p *= dpdq;
        }
        pt
    }

    /// The settings in use.
    pub fn settings(&self) -> &ContinuationSettings {
        &self.settings
    }

    /// The weighted inner product in use.
    pub fn weights(&self) -> &Weights<P::N> {
        &self.weights
    }

    /// The step size that the next step will try.
    pub fn current_ds(&self) -> f64 {
        self.ds
    }

    /// Why the iteration stopped (`None` while it is still running).
    pub fn stop_reason(&self) -> Option<&StopReason> {
        if self.done || self.stop.is_some() {
            self.stop.as_ref()
        } else {
            None
        }
    }

    fn advance(&mut self) -> Result<Point<P::N>> {
        let s = &self.settings;
        let w = &self.weights;
        let prev = self.last.as_ref().expect("advance is called after the start point");
        let cos_max = s.max_angle.cos();
        let mut ds = self.ds;
        let mut refinements = 0u32;
        loop {
            let x_pred = &prev.x + &prev.tangent_x * ds;
            let p_pred = prev.p + prev.tangent_p * ds;
            let attempt = correct_arclength(&self.problem, &x_pred, p_pred, &prev.tangent_x, prev.tangent_p, s, w)
                .and_then(|c| tangent(&c.lin, &prev.tangent_x, prev.tangent_p, w).map(|t| (c, t)));
            match attempt {
                Ok((c, t)) => {
                    let cosang = w.dot(&t.tx, t.tp, &prev.tangent_x, prev.tangent_p);
                    // jump guard: on a smooth branch the secant lies between
                    // the two tangents, and its angles with them add up to
                    // the tangents' angle (exactly, on a circular arc). A
                    // corrector that landed on another branch gives a secant
                    // oblique to both (its distance from the predictor is
                    // tan(angle) times the step), or, on a nearly parallel
                    // neighbour, angles that add up to about twice the turn
                    let (sx, sp) = (&c.x - &prev.x, c.p - prev.p);
                    let sn = w.norm(&sx, sp);
                    let jumped = sn > 0.0 && {
                        let angle = |cos: f64| cos.clamp(-1.0, 1.0).acos();
                        let a0 = angle(w.dot(&sx, sp, &prev.tangent_x, prev.tangent_p) / sn);
                        let a1 = angle(w.dot(&sx, sp, &t.tx, t.tp) / sn);
                        a0 > s.max_angle || a1 > s.max_angle || a0 + a1 > JUMP_ANGLE_SUM * angle(cosang) + JUMP_ANGLE_SLACK * s.max_angle
                    };
                    if (cosang < cos_max || jumped) && 0.5 * ds >= s.ds_min {
                        ds *= 0.5;
                        continue;
                    }
                    let (iters, contraction) = (c.iterations, c.contraction);
                    let next = next_step(s, ds, iters, contraction, cosang);
                    let (c, t, ds_used) = match self.user_point(prev, &c, ds) {
                        Some((cu, tu, dsu)) => (cu, tu, dsu),
                        None => (c, t, ds),
                    };
                    let step = prev.step + 1;
                    let arclength = prev.arclength + ds_used;
                    let mut pt = self.make_point(c, t.tx, t.tp, t.det_sign, arclength, step, ds_used)?;
                    let noisy = count_at_noise_level(&self.problem, s, w, prev, &mut pt);
                    let (mut found, mut warnings) = detect_between(&self.problem, s, w, prev, &pt)?;
                    // a change of the unstable count that the events do not
                    // account for, or a test function that jumps instead of
                    // crossing zero: a shorter step resolves a smooth
                    // stretch, and after a landing on a neighbouring branch
                    // it stays on this one (checked before the folds are
                    // refined: a retried step would discard that work)
                    let unresolved = warnings.iter().any(|w| match w {
                        BranchWarning::UnexplainedStabilityChange { unstable_before, unstable_after, .. } => unstable_before != unstable_after,
                        BranchWarning::BranchJump { .. } => true,
                        _ => false,
                    });
                    if unresolved && refinements < MAX_EVENT_REFINEMENTS && 0.5 * ds >= s.ds_min {
                        refinements += 1;
                        ds *= 0.5;
                        continue;
                    }
                    for b in found.iter_mut().filter(|b| b.kind == BifurcationKind::Fold) {
                        self.refine_fold(b, ds_used);
                    }
                    found.retain(|b| {
                        let p = self.problem.to_p(b.p);
                        p >= s.p_min && p <= s.p_max
                    });
                    pt.bifurcations = found;
                    warnings.extend(noisy);
                    pt.warnings = warnings;
                    self.ds = next;
                    return Ok(pt);
                }
                Err(
                    ContinuationError::NewtonFailed { .. }
                    | ContinuationError::NonFinite { .. }
                    | ContinuationError::SingularJacobian { .. },
                ) => {
                    ds *= 0.5;
                    if ds < s.ds_min {
                        return Err(ContinuationError::StepCollapsed { p: self.problem.to_p(prev.p), ds });
                    }
                }
                Err(e) => return Err(e),
            }
        }
    }

    /// Compute the next point (same as [`Iterator::next`]).
    pub fn next_point(&mut self) -> Option<Result<Point<P::N>>> {
        if self.done {
            return None;
        }
        if let Some(pt) = self.pending.take() {
            self.last = Some(pt.clone());
            let mut out = self.external(pt);
            if let Some((b, w)) = self.start_extras.take() {
                out.bifurcations = b;
                out.warnings = w;
            }
            return Some(Ok(out));
        }
        if self.stop.is_some() {
            self.done = true;
            return None;
        }
        match self.advance() {
            Ok(pt) => {
                self.steps += 1;
                let p = self.problem.to_p(pt.p);
                if p < self.settings.p_min || p > self.settings.p_max {
                    self.stop = Some(StopReason::ParameterBound);
                } else if self.steps >= self.settings.max_steps {
                    self.stop = Some(StopReason::MaxSteps);
                }
                self.last = Some(pt.clone());
                Some(Ok(self.external(pt)))
            }
            Err(e) => {
                self.stop = Some(StopReason::Error(e.clone()));
                self.done = true;
                Some(Err(e))
            }
        }
    }

    /// Run to the end and collect the branch. A mid-run error ends the run
    /// and is recorded in [`Branch::stop_reason`] (points computed so far are kept).
    pub fn run(mut self) -> Branch<P::N> {
        let mut points = Vec::new();
        let mut bifurcations = Vec::new();
        let mut warnings = Vec::new();
        while let Some(r) = self.next_point() {
            match r {
                Ok(pt) => {
                    bifurcations.extend(pt.bifurcations.iter().cloned());
                    warnings.extend(pt.warnings.iter().cloned());
                    points.push(pt);
                }
                Err(_) => break,
            }
        }
        Branch { points, bifurcations, warnings, stop_reason: self.stop.clone().unwrap_or(StopReason::MaxSteps) }
    }
}

impl<P: Problem> Iterator for Continuation<'_, P>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    type Item = Result<Point<P::N>>;
    fn next(&mut self) -> Option<Self::Item> {
        self.next_point()
    }
}

/// The next step after an accepted step `ds` (see [`Continuation`], step 4).
/// [`StepControl::Iterations`]: the iteration-count rule;
/// [`StepControl::Contraction`]: `ds · r` with `r = min(step_growth, sqrt(contraction_target / θ), (max_angle / 2) / α)`,
/// `θ` the corrector's contraction and `α` the angle between the two
/// tangents, then `r ≥ 1/2`; `r = 1/2` after a hard correction
/// (`≥ 70 %` of `newton_max_iter`); clamped to `[ds_min, ds_max]`.
fn next_step(s: &ContinuationSettings, ds: f64, iterations: usize, contraction: f64, cos_angle: f64) -> f64 {
    let hard = iterations as f64 >= 0.7 * s.newton_max_iter as f64;
    if s.step_control == StepControl::Iterations {
        return if iterations <= 3 {
            (ds * s.step_growth).min(s.ds_max)
        } else if hard {
            (0.5 * ds).max(s.ds_min)
        } else {
            ds
        };
    }
    let mut r = s.step_growth;
    if contraction > 0.0 {
        r = r.min((s.contraction_target / contraction).sqrt());
    }
    let angle = cos_angle.clamp(-1.0, 1.0).acos();
    if angle > 0.0 {
        r = r.min(0.5 * s.max_angle / angle);
    }
    r = r.max(0.5);
    if hard {
        r = 0.5;
    }
    (ds * r).clamp(s.ds_min, s.ds_max)
}

/// With [`ParameterMap::Log`] the start parameter must be `> 0`.
fn check_log_start(settings: &ContinuationSettings, p0: f64) -> Result<()> {
    if settings.parameter_map == ParameterMap::Log && !(p0 > 0.0) {
        return Err(ContinuationError::InvalidSettings {
            field: "parameter_map",
            reason: format!("ParameterMap::Log continues in ln p: the start parameter {p0} must be > 0"),
        });
    }
    Ok(())
}

/// Convenience: `Continuation::new(problem, x0, p0, settings)?.run()`.
pub fn continuation<P: Problem>(
    problem: &P,
    x0: &OVector<f64, P::N>,
    p0: f64,
    settings: ContinuationSettings,
) -> Result<Branch<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    Ok(Continuation::new(problem, x0, p0, settings)?.run())
}
