//! Curves of folds of cycles (limit points of cycles, LPC) in two parameters.
//!
//! ## The system
//!
//! For a two-parameter field `x' = f(x, p1, p2)` ([`Problem2`]) the
//! collocation equations of the periodic boundary-value problem (module
//! [`super`]: `u' = T f(u, p1, p2)` at the Gauss points of a fixed mesh,
//! `u(1) = u(0) + ρ`) together with the integral phase condition
//! `∫₀¹ ⟨u − u_ref, u_ref'⟩ dτ = 0` form an algebraic system
//!
//! ```text
//! G(y, p1, p2) = 0,    y = (u nodes, T) ∈ R^{n·NTST·NCOL + 1},
//! ```
//!
//! as many equations as unknowns ([`CollocationSystem`], itself a
//! [`Problem2`] with state `y`). A fold of cycles is a fold of `G` with
//! respect to `p1`: `G_y` is singular (the nontrivial multiplier `+1`
//! joins the trivial one). Its curve in `(p1, p2)` is continued by the
//! fold-curve engine of [`crate::continuation::codim2`] on `G`: the
//! minimally augmented system `G = 0`, `σ = 0` with
//! `[[G_y, b], [cᵀ, 0]] (v, σ) = (0, 1)` (Doedel, Govaerts and Kuznetsov,
//! *Computation of periodic solution bifurcations in ODEs using bordered
//! systems*, SIAM J. Numer. Anal. 2003; BifurcationKit.jl's fold of
//! periodic orbits), pseudo-arclength in `p2` with that engine's step
//! control. Every derivative — `G_y`, and the second derivatives in
//! `σ_z = −wᵀ (G_y)_z v` — comes from dual-number passes of the user's
//! field through the collocation equations; no finite differences. The
//! phase reference `u_ref` is moved to each accepted orbit (AUTO's rule), so
//! the time shift stays fixed relative to the current orbit.
//!
//! `G_y` is dense here (`O(N³)` per linear solve, `N` the number of
//! unknowns): meant for small meshes (`N` up to a few hundred).
//!
//! ## Starts
//!
//! * [`continue_cycle_fold`] from a located fold of cycles
//!   ([`super::CycleBifurcationKind::Fold`] of an [`super::OrbitBranch`]
//!   computed on [`Freeze::first`] at some `p2`);
//! * [`cycle_fold_start_near_generalized_hopf`] from a generalised Hopf
//!   (Bautin) point of a Hopf curve: near it the fold-of-cycles curve leaves
//!   the Hopf curve tangentially on the side where `l1 > 0`, so the orbit
//!   family born at the Hopf point at `p2 = p2_GH ± offset` on that side
//!   turns at a fold of cycles close to the Hopf point; that fold is the start.

use super::super::codim2::{CurveContinuation, CurveKind, CurvePoint, CurveSettings, CurveStart, CurveStop, CurveSystem, Freeze, Problem2};
use super::super::error::{ContinuationError, Result};
use super::super::problem::{DimAllocator, DualScalar};
use super::super::settings::Direction;
use super::collocation::{Orbit, PhaseRef, Scheme};
use super::{CycleBifurcationKind, OrbitContinuation, OrbitSettings};
use nalgebra::allocator::Allocator;
use nalgebra::{DVector, DefaultAllocator, Dim, Dyn, OVector, U1};
use std::cell::RefCell;

/// The collocation equations and the phase condition of the periodic
/// boundary-value problem of a [`Problem2`] on a fixed mesh, as an algebraic
/// system `G(y, p1, p2)` in `y = (u nodes, T)` (module docs): a [`Problem2`]
/// with state dimension `n·NTST·NCOL + 1`.
///
/// Rows: `u'(z) − T f(u(z), p1, p2)` at every collocation point `z` (the
/// layout of [`Orbit`]), then `∫₀¹ ⟨u − u_ref, u_ref'⟩ dτ` by the Gauss
/// quadrature. The continuation norm weights the node values by `h_j/NCOL`
/// (an `L²` norm of `u`) and `T` by one.
pub struct CollocationSystem<'a, P: Problem2> {
    problem: &'a P,
    template: Orbit,
    scheme: Scheme,
    phase: RefCell<PhaseRef>,
}

impl<'a, P: Problem2> CollocationSystem<'a, P>
where
    DefaultAllocator: Allocator<P::N>,
{
    /// The system on the mesh, `NCOL` and rotation of `orbit`, with `orbit`
    /// as the phase reference. Errors: a dimension that does not match the
    /// problem, a mesh with fewer than two intervals, `NCOL` outside `1..=7`,
    /// a non-finite orbit or `T ≤ 0`.
    pub fn new(problem: &'a P, orbit: &Orbit) -> Result<Self> {
        let n = problem.dim().value();
        if orbit.n != n || orbit.rotation.len() != n {
            return Err(ContinuationError::DimensionMismatch { expected: n, got: orbit.n });
        }
        if orbit.ntst < 2 || orbit.ncol == 0 || orbit.ncol > 7 || orbit.mesh.len() != orbit.ntst + 1 || orbit.u.len() != n * orbit.nodes() {
            return Err(ContinuationError::InvalidSettings { field: "ntst/ncol", reason: "orbit needs ntst >= 2, ncol in 1..=7 and matching node values".into() });
        }
        if !orbit.is_finite() || orbit.period <= 0.0 {
            return Err(ContinuationError::NonFinite { context: "start orbit (period must be > 0)" });
        }
        let scheme = Scheme::new(orbit.ncol);
        let phase = RefCell::new(PhaseRef::new(orbit, &scheme));
        Ok(CollocationSystem { problem, template: orbit.clone(), scheme, phase })
    }

    /// `y = (u nodes, T)` of an orbit on this mesh.
    pub fn pack(&self, orbit: &Orbit) -> DVector<f64> {
        let mut y = orbit.u.clone();
        y.push(orbit.period);
        DVector::from_vec(y)
    }

    /// The orbit of `y` at `p1` (the orbit's `p`).
    pub fn orbit(&self, y: &[f64], p1: f64) -> Orbit {
        let nu = self.template.u.len();
        Orbit { u: y[..nu].to_vec(), period: y[nu], p: p1, ..self.template.clone() }
    }

    /// Move the phase reference to the orbit `y` (which then satisfies the
    /// phase condition exactly).
    pub fn set_phase_reference(&self, y: &[f64]) {
        let o = self.orbit(y, self.template.p);
        *self.phase.borrow_mut() = PhaseRef::new(&o, &self.scheme);
    }
}

impl<P: Problem2> Problem2 for CollocationSystem<'_, P>
where
    DefaultAllocator: Allocator<P::N>,
{
    type N = Dyn;

    fn dim(&self) -> Dyn {
        Dyn(self.template.u.len() + 1)
    }

    fn residual2<D: DualScalar>(&self, y: &OVector<D, Dyn>, p1: D, p2: D) -> OVector<D, Dyn>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        let o = &self.template;
        let (n, m, s) = (o.n, o.ncol, &self.scheme);
        let nu = o.u.len();
        let nodes = o.nodes();
        let nd = self.problem.dim();
        let period = y[nu];
        let phase = self.phase.borrow();
        let mut out = OVector::<D, Dyn>::from_element_generic(Dyn(nu + 1), U1, D::zero());
        let mut ph = D::zero();
        let node = |idx: usize, a: usize| -> D {
            if idx >= nodes {
                y[(idx - nodes) * n + a] + D::from(o.rotation[a])
            } else {
                y[idx * n + a]
            }
        };
        for j in 0..o.ntst {
            let h = o.mesh[j + 1] - o.mesh[j];
            for k in 0..m {
                let row = (j * m + k) * n;
                let mut x = vec![D::zero(); n];
                let mut dx = vec![D::zero(); n];
                for i in 0..=m {
                    let (l, dl) = (D::from(s.lag[k][i]), D::from(s.dlag[k][i] / h));
                    for a in 0..n {
                        let v = node(j * m + i, a);
                        x[a] += l * v;
                        dx[a] += dl * v;
                    }
                }
                let xo = OVector::<D, P::N>::from_iterator_generic(nd, U1, x.iter().copied());
                let f = self.problem.residual2(&xo, p1, p2);
                let w = D::from(h * s.gw[k]);
                for a in 0..n {
                    out[row + a] = dx[a] - period * f[a];
                    ph += w * (x[a] - D::from(phase.x[row + a])) * D::from(phase.dx[row + a]);
                }
            }
        }
        out[nu] = ph;
        out
    }

    fn state_weights(&self) -> Option<OVector<f64, Dyn>>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        let o = &self.template;
        let mut w = Vec::with_capacity(o.u.len() + 1);
        for j in 0..o.ntst {
            let h = (o.mesh[j + 1] - o.mesh[j]) / o.ncol as f64;
            w.extend(std::iter::repeat_n(h, o.ncol * o.n));
        }
        w.push(1.0);
        Some(DVector::from_vec(w))
    }

    fn name(&self) -> &str {
        self.problem.name()
    }
}

/// One point of a fold-of-cycles curve.
#[derive(Clone, Debug)]
pub struct CycleFoldPoint {
    /// The orbit at the fold of cycles (`orbit.p` is `p1`).
    pub orbit: Orbit,
    /// The second parameter.
    pub p2: f64,
    /// Arclength of the augmented system from the start (negative on the
    /// backward half of a two-sided run).
    pub arclength: f64,
}

/// A computed fold-of-cycles curve.
#[derive(Clone, Debug)]
pub struct CycleFoldCurve {
    /// All points in one sense along the curve (the start among them).
    pub points: Vec<CycleFoldPoint>,
    /// Points exactly at the requested values ([`CurveSettings::at_p1`], [`CurveSettings::at_p2`]).
    pub at: Vec<CycleFoldPoint>,
    /// Why the (last) half ended.
    pub stop: CurveStop,
    /// Why the backward half ended (two-sided runs).
    pub stop_backward: Option<CurveStop>,
}

fn to_point<P: Problem2>(sys: &CollocationSystem<'_, P>, p: &CurvePoint<Dyn>) -> CycleFoldPoint
where
    DefaultAllocator: Allocator<P::N>,
{
    CycleFoldPoint { orbit: sys.orbit(p.x.as_slice(), p.p1), p2: p.p2, arclength: p.arclength }
}

/// One sense of a fold-of-cycles run: the start corrected at fixed `p2`,
/// then pseudo-arclength steps, the phase reference moved to each accepted orbit.
fn run_half<P: Problem2>(problem: &P, start: &Orbit, p2: f64, settings: &CurveSettings) -> Result<(Vec<CycleFoldPoint>, Vec<CycleFoldPoint>, CurveStop)>
where
    DefaultAllocator: DimAllocator<P::N> + DimAllocator<Dyn>,
{
    let sys = CollocationSystem::new(problem, start)?;
    let curve_sys: CurveSystem<'_, CollocationSystem<'_, P>> = CurveSystem::new(&sys, CurveKind::Fold)?;
    let cs = CurveStart::<Dyn> { x: sys.pack(start), p1: start.p, p2, omega: 0.0 };
    let mut settings = settings.clone();
    // the codimension-two tests of fold curves (cusp, Bogdanov–Takens,
    // fold-Hopf) are those of an equilibrium; they are not monitored here
    settings.detect_codim2 = false;
    settings.lyapunov = false;
    let mut run = CurveContinuation::new(&curve_sys, &cs, settings)?;
    let (mut points, mut at) = (Vec::new(), Vec::new());
    while let Some(step) = run.next_step() {
        let Ok(step) = step else { break };
        points.push(to_point(&sys, &step.point));
        at.extend(step.at.iter().map(|p| to_point(&sys, p)));
        sys.set_phase_reference(step.point.x.as_slice());
    }
    let stop = run.stop_reason().cloned().unwrap_or(CurveStop::MaxSteps);
    if points.is_empty() {
        return Err(match stop {
            CurveStop::Error(e) => e,
            _ => ContinuationError::NonFinite { context: "fold-of-cycles start" },
        });
    }
    Ok((points, at, stop))
}

/// Continue the curve of folds of cycles of `problem` in `(p1, p2)` through
/// the fold of cycles `start` (an orbit with `start.p = p1`, e.g. the
/// [`super::CycleBifurcation::orbit`] of a located fold of the family on
/// [`Freeze::first`]`(problem, p2)`), on `start`'s mesh.
///
/// `settings` as for equilibrium curves ([`CurveSettings`]: `continuation`
/// bounds and steps `p2`, `p1_min`/`p1_max` bound `p1`, requested values
/// `at_p1`/`at_p2`); its codimension-two flags are ignored. With `both` the
/// curve is continued in both senses of `p2` (the backward half reversed and
/// put first, so the points run in one sense).
///
/// Errors: a start that does not correct onto the curve (not near a fold of
/// cycles, or a singular augmented system), bad settings or a bad orbit.
pub fn continue_cycle_fold<P: Problem2>(problem: &P, start: &Orbit, p2: f64, settings: &CurveSettings, both: bool) -> Result<CycleFoldCurve>
where
    DefaultAllocator: DimAllocator<P::N> + DimAllocator<Dyn>,
{
    settings.validate()?;
    if !p2.is_finite() {
        return Err(ContinuationError::NonFinite { context: "fold-of-cycles start p2" });
    }
    let mut fw = settings.clone();
    if both {
        fw.continuation.direction = Direction::Forward;
    }
    let (points, at, stop) = run_half(problem, start, p2, &fw)?;
    if !both {
        return Ok(CycleFoldCurve { points, at, stop, stop_backward: None });
    }
    let mut bw = settings.clone();
    bw.continuation.direction = Direction::Backward;
    let (back, back_at, back_stop) = run_half(problem, start, p2, &bw)?;
    let flip = |mut p: CycleFoldPoint| {
        p.arclength = -p.arclength;
        p
    };
    let mut all: Vec<CycleFoldPoint> = back.into_iter().skip(1).rev().map(flip).collect();
    all.extend(points);
    let mut all_at: Vec<CycleFoldPoint> = back_at.into_iter().rev().map(flip).collect();
    all_at.extend(at);
    Ok(CycleFoldCurve { points: all, at: all_at, stop, stop_backward: Some(back_stop) })
}

/// A fold of cycles next to a generalised Hopf point `gh` (a point of a Hopf
/// curve of `problem`, e.g. [`super::super::codim2::Codim2Point::point`] of
/// kind `GeneralizedHopf`): the Hopf point at `p2 = gh.p2 ± offset` on the
/// side where `l1 > 0` (corrected on the Hopf curve at that `p2`), the orbit
/// family born there continued by [`OrbitContinuation::from_hopf`] with
/// `orbit_settings` (mesh, steps, `p_min`/`p_max` bound `p1`) from RMS
/// amplitude `amplitude`, and its first located fold of cycles. Returns that
/// orbit (`p = p1`) and its `p2`: the start of [`continue_cycle_fold`].
///
/// Errors: no side with `l1 > 0`, or no fold of cycles on the family
/// within `orbit_settings` (take `offset` smaller or the bounds wider).
pub fn cycle_fold_start_near_generalized_hopf<P: Problem2>(problem: &P, gh: &CurvePoint<P::N>, offset: f64, amplitude: f64, orbit_settings: &OrbitSettings) -> Result<(Orbit, f64)>
where
    DefaultAllocator: DimAllocator<P::N> + DimAllocator<Dyn>,
{
    if !(offset.is_finite() && offset > 0.0) {
        return Err(ContinuationError::InvalidSettings { field: "offset", reason: "must be finite and > 0".into() });
    }
    let omega = gh.omega.ok_or(ContinuationError::InvalidSettings { field: "gh", reason: "not a point of a Hopf curve".into() })?;
    let hopf = CurveSystem::new(problem, CurveKind::Hopf)?;
    let mut last_err = None;
    for sign in [1.0, -1.0] {
        let p2 = gh.p2 + sign * offset;
        let start = CurveStart { x: gh.x.clone(), p1: gh.p1, p2, omega };
        let mut settings = CurveSettings { detect_codim2: false, lyapunov: true, ..Default::default() };
        // only the corrected start is used; the interval just contains it
        settings.continuation.p_min = p2 - offset;
        settings.continuation.p_max = p2 + offset;
        let hp = match CurveContinuation::new(&hopf, &start, settings).and_then(|mut c| c.next_step().unwrap_or(Err(ContinuationError::NonFinite { context: "Hopf point" }))) {
            Ok(s) => s.point,
            Err(e) => {
                last_err = Some(e);
                continue;
            }
        };
        let (Some(l1), Some(om)) = (hp.l1, hp.omega) else { continue };
        if !(l1 > 0.0) || (hp.p2 - p2).abs() > 1e-9 * (1.0 + p2.abs()) {
            continue;
        }
        let frozen = Freeze::first(problem, p2);
        let family = OrbitContinuation::from_hopf(&frozen, &hp.x, hp.p1, om, Some(l1), amplitude, orbit_settings.clone())?;
        for pt in family {
            let pt = pt?;
            if let Some(b) = pt.bifurcations.iter().find(|b| b.kind == CycleBifurcationKind::Fold && b.located) {
                return Ok((b.orbit.clone(), p2));
            }
        }
        return Err(ContinuationError::BranchSwitchFailed {
            reason: format!("no fold of cycles on the family from the Hopf point at p2 = {p2} (l1 = {l1:.3e}) within the orbit settings"),
        });
    }
    Err(last_err.unwrap_or(ContinuationError::BranchSwitchFailed { reason: "l1 is not positive on either side of the generalised Hopf point".into() }))
}
