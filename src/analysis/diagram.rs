//! The bifurcation diagram in `omega`: planar tumbling, the pitchfork
//! `omega_0` where it loses stability, the helical branches found by branch
//! switching there (without being told where they are), and the step-out of
//! the stable helical branch.

use super::branch::{continue_branch, start_from_guess, state_distance, SwimmerBifurcation, SwimmerBranch};
use super::error::AnalysisError;
use crate::continuation::{switch_branch, BifurcationKind, ContinuationSettings, ParameterMap, Side, StepControl, StopReason};
use crate::branches::{tumbling_delta, tumbling_phase, TumblingState};
use crate::model::chart::{rot_x, rot_z};
use crate::model::Swimmer;
use nalgebra::Matrix3;

/// Settings of [`bifurcation_diagram`].
#[derive(Debug, Clone, PartialEq)]
pub struct DiagramSettings {
    /// Frequency at which tumbling is started (small, `> 0`; lowered
    /// automatically to where tumbling bends the joint by 0.05 rad if that is smaller).
    pub omega_start: f64,
    /// Upper bound of the continuation in `omega`.
    pub omega_max: f64,
    /// Upper bound of the step-out search (`>= omega_max`). Past the
    /// continuation the search goes on along the closed-form helical branch
    /// ([`super::helical`]) until the weak eigenvalue pair follows its
    /// large-`omega` law `Re lambda ~ -C / omega^2` (see [`SearchReason`]),
    /// or up to this bound.
    pub search_max: f64,
    /// Engine settings (`p_min`, `p_max` are set from the two fields above).
    /// Default: continuation in `ln omega`
    /// ([`crate::continuation::ParameterMap::Log`]; `ds`, `ds_max` are
    /// arclengths in `(x, ln omega)`), `ds = 0.01`, `ds_max = 0.25`, step
    /// control from the corrector's contraction and the tangent angle
    /// ([`crate::continuation::StepControl::Contraction`]),
    /// `max_steps = 5000`: points spaced about evenly in `ln omega`, so a
    /// branch over several decades takes a number of steps proportional to
    /// the number of decades (the stable helical branch at alpha = 1 from
    /// `omega_0` to `omega = 1e4` about 60).
    pub continuation: ContinuationSettings,
}

impl Default for DiagramSettings {
    fn default() -> Self {
        let (omega_start, omega_max) = (0.02, 100.0);
        // the bounds are set from omega_start and omega_max at every run
        let bounds = ContinuationSettings::within(0.5 * omega_start, omega_max);
        let continuation = ContinuationSettings {
            ds: 0.01,
            ds_max: 0.25,
            max_steps: 5000,
            parameter_map: ParameterMap::Log,
            step_control: StepControl::Contraction,
            ..bounds
        };
        DiagramSettings { omega_start, omega_max, search_max: 1e5, continuation }
    }
}

impl DiagramSettings {
    fn validate(&self) -> Result<ContinuationSettings, AnalysisError> {
        if !(self.omega_start.is_finite() && self.omega_start > 0.0) {
            return Err(AnalysisError::InvalidSettings { field: "omega_start", reason: "must be finite and > 0" });
        }
        if !(self.omega_max.is_finite() && self.omega_max > self.omega_start) {
            return Err(AnalysisError::InvalidSettings { field: "omega_max", reason: "must be finite and > omega_start" });
        }
        if !(self.search_max.is_finite() && self.search_max >= self.omega_max) {
            return Err(AnalysisError::InvalidSettings { field: "search_max", reason: "must be finite and >= omega_max" });
        }
        // omega_0 (a branch point where tumbling loses stability) and the
        // step-out (Hopf or fold on the stable branch) are read from stability
        if !self.continuation.detect.stability {
            return Err(AnalysisError::InvalidSettings { field: "continuation.detect.stability", reason: "must be true: omega_0 and the step-out are read from stability" });
        }
        if !self.continuation.detect.hopf {
            return Err(AnalysisError::InvalidSettings { field: "continuation.detect.hopf", reason: "must be true: the step-out may be a Hopf bifurcation" });
        }
        if !(self.continuation.detect.branch_point && self.continuation.detect.fold) {
            return Err(AnalysisError::InvalidSettings { field: "continuation.detect", reason: "branch points and folds must be detected: the helical branches are switched onto at branch points, the step-out may be a fold" });
        }
        let mut c = self.continuation.clone();
        c.p_min = 0.5 * self.omega_start;
        c.p_max = self.omega_max;
        c.validate()?;
        Ok(c)
    }
}

/// How the stable helical branch loses stability.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOut {
    /// A Hopf bifurcation: a complex pair crosses at `+- i imag`.
    Hopf {
        /// `omega_s`.
        omega: f64,
        /// Joint angle there.
        delta: f64,
        /// Crossing frequency `|Im lambda|` (units `1/t_m`).
        imag: f64,
        /// First Lyapunov coefficient (sign: `< 0` supercritical).
        l1: Option<f64>,
        /// The defining system converged at the point (Hopf: `Delta_3 = 0` on
        /// the closed-form branch, or the engine's located point).
        located: bool,
        /// Estimated error of `omega` (units `1/t_m`).
        accuracy: f64,
    },
    /// A fold (saddle-node) of the helical branch.
    Fold {
        /// `omega_s`.
        omega: f64,
        /// Joint angle there.
        delta: f64,
        /// The engine located the fold (see [`crate::continuation::Bifurcation::located`]).
        located: bool,
        /// Estimated error of `omega` (units `1/t_m`).
        accuracy: f64,
    },
    /// Stable up to the continuation bound.
    NotFound {
        /// The largest `omega` the search covered.
        search_limit: f64,
    },
}

impl StepOut {
    /// `"hopf"`, `"fold"` or `"none"`.
    pub fn kind(&self) -> &'static str {
        match self {
            StepOut::Hopf { .. } => "hopf",
            StepOut::Fold { .. } => "fold",
            StepOut::NotFound { .. } => "none",
        }
    }
    /// `omega_s`, if found.
    pub fn omega(&self) -> Option<f64> {
        match self {
            StepOut::Hopf { omega, .. } | StepOut::Fold { omega, .. } => Some(*omega),
            StepOut::NotFound { .. } => None,
        }
    }
}

/// A helical branch with the sense of its swimming.
#[derive(Debug, Clone)]
pub struct HelicalBranch {
    /// `+1` if it swims towards `+z` (V_z > 0 just after the branch point), `-1` otherwise.
    pub twin: i8,
    /// Frequency of the branch point it was switched from.
    pub from_omega: f64,
    /// The tumbling state it was switched from: `1` ([`Diagram::tumbling`])
    /// or `2` ([`Diagram::tumbling_2`]).
    pub from_tumbling: u8,
    /// The continued branch.
    pub branch: SwimmerBranch,
}

/// The whole diagram at `h = 0`.
#[derive(Debug, Clone)]
pub struct Diagram {
    /// Planar tumbling from `omega_start` on (through its folds): state A
    /// ([`TumblingState::A`], lagging the field by less than a quarter turn).
    pub tumbling: SwimmerBranch,
    /// The second planar tumbling state T2 ([`TumblingState::B`], the
    /// complementary phase `psi - beta = pi - asin(omega r_zz)`), continued
    /// from `omega_start` when it is not part of [`Self::tumbling`]. The two
    /// meet at the fold where `|omega r_zz(delta)| = 1`; a soft joint bends to
    /// `delta -> pi` before that fold, and T2 is then a branch of its own,
    /// with branch points of its own (helical pairs born unstable).
    pub tumbling_2: Option<SwimmerBranch>,
    /// Every helical branch switched onto at a branch point of either tumbling state, both sides.
    pub helical: Vec<HelicalBranch>,
    /// The branch point where tumbling loses stability (the paper's `omega_0`).
    pub omega_0: Option<SwimmerBifurcation>,
    /// Step-out of the stable helical branch born at `omega_0`.
    pub step_out: StepOut,
    /// Largest `omega` covered.
    pub search_limit: f64,
    /// Why the step-out search stopped there.
    pub search_reason: SearchReason,
}

/// Why the step-out search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SearchReason {
    /// The stable branch lost stability (the step-out was found).
    Found,
    /// The weak eigenvalue pair follows its derived asymptotic law
    /// `Re lambda = -C / omega^2`, `C > 0` ([`crate::branches::weak_pair`]), to
    /// the accuracy of its next order over a decade at `omega >= 1e4` (where
    /// the expansion is not available: `omega^2 Re lambda` constant to 2 %
    /// over a decade): the branch stays stable beyond.
    Asymptotic,
    /// The bound `search_max` (or `omega_max`) was reached first.
    Bound,
    /// The weak pair's real part fell to the rounding level of the
    /// (balanced) Jacobian, `64 eps ||f_x||`, before the asymptotic law was
    /// established: its sign cannot be decided beyond, so nothing is claimed
    /// there.
    Precision,
    /// No stable helical branch to search on.
    NoStableBranch,
}

impl SearchReason {
    /// `"found"`, `"asymptotic"`, `"bound"`, `"precision"` or `"no_stable_branch"` (JSON `search_reason`).
    pub fn name(&self) -> &'static str {
        match self {
            SearchReason::Found => "found",
            SearchReason::Asymptotic => "asymptotic",
            SearchReason::Bound => "bound",
            SearchReason::Precision => "precision",
            SearchReason::NoStableBranch => "no_stable_branch",
        }
    }
}

impl Diagram {
    /// The stable helical branch born at `omega_0`, if any: the one swimming
    /// towards `+z` when both twins are stable (at `h = 0` they are mirror images).
    pub fn stable_helical(&self) -> Option<&HelicalBranch> {
        let w0 = self.omega_0.as_ref()?.point.omega;
        let mut born: Vec<&HelicalBranch> = self
            .helical
            .iter()
            .filter(|h| (h.from_omega - w0).abs() < 1e-9 * w0.max(1.0))
            .filter(|h| h.branch.points.first().is_some_and(|p| p.stable()))
            .collect();
        born.sort_by_key(|h| -h.twin);
        born.first().copied()
    }
}

/// Loss of stability with increasing `omega` of the first stable stretch of
/// `branch` (in the order of its points): the end of that stretch with the
/// larger `omega`; `NotFound` when the stretch reaches the end of the branch
/// there (up to its largest `omega`).
///
/// The kind (Hopf or fold) is that of the located bifurcation on the segment
/// where the stretch ends; the stretch is read from the points' eigenvalue
/// counts, not from the bifurcations' before/after bookkeeping, so that it
/// does not depend on the direction in which the segment was continued
/// (a branch may come back down in `omega` after a fold).
pub fn first_loss_of_stability(branch: &SwimmerBranch) -> StepOut {
    let pts = &branch.points;
    let search_limit = pts.iter().map(|p| p.omega).fold(f64::NAN, f64::max);
    let not_found = StepOut::NotFound { search_limit };
    let Some(i0) = pts.iter().position(|p| p.stable()) else { return not_found };
    let i1 = pts[i0..].iter().position(|p| !p.stable()).map_or(pts.len() - 1, |k| k + i0 - 1);
    // the boundary segment (last stable, first unstable) at the upper-omega end
    let (a, b) = if pts[i1].omega >= pts[i0].omega {
        if i1 + 1 >= pts.len() {
            return not_found;
        }
        (&pts[i1], &pts[i1 + 1])
    } else {
        if i0 == 0 {
            return not_found;
        }
        (&pts[i0], &pts[i0 - 1])
    };
    let on_segment = |x: &SwimmerBifurcation| state_distance(a, &x.point) + state_distance(&x.point, b) - state_distance(a, b);
    let located = branch
        .bifurcations
        .iter()
        .min_by(|x, y| on_segment(x).total_cmp(&on_segment(y)))
        .filter(|x| on_segment(x) < 0.5 * state_distance(a, b) + 1e-9);
    // a converged defining system carries its own error estimate; otherwise
    // the point is only known to lie between the two continued points
    let accuracy_of = |x: &SwimmerBifurcation| if x.raw.located { x.raw.accuracy.p } else { 0.5 * (b.omega - a.omega).abs() };
    match located {
        Some(x) if x.kind == BifurcationKind::Hopf => {
            let h = x.hopf.as_ref();
            StepOut::Hopf {
                omega: x.point.omega,
                delta: x.point.delta,
                imag: h.map_or(f64::NAN, |h| h.omega),
                l1: h.and_then(|h| h.l1),
                located: x.raw.located,
                accuracy: accuracy_of(x),
            }
        }
        Some(x) => StepOut::Fold { omega: x.point.omega, delta: x.point.delta, located: x.raw.located, accuracy: accuracy_of(x) },
        None => {
            // not located: classify by the eigenvalues that became unstable
            let complex = b.eigenvalues.iter().any(|c| c.re > 0.0 && c.im.abs() > 1e-9);
            let omega = 0.5 * (a.omega + b.omega);
            let delta = 0.5 * (a.delta + b.delta);
            if complex {
                let imag = b.eigenvalues.iter().filter(|c| c.re > 0.0).map(|c| c.im.abs()).fold(0.0, f64::max);
                StepOut::Hopf { omega, delta, imag, l1: None, located: false, accuracy: 0.5 * (b.omega - a.omega).abs() }
            } else {
                StepOut::Fold { omega, delta, located: false, accuracy: 0.5 * (b.omega - a.omega).abs() }
            }
        }
    }
}

/// Slow tumbling at small `omega` from the closed form (state A, the one
/// that lags the field by less than a quarter turn, or state B):
/// orientation `R_x(pi) R_z(psi - beta)` and joint angle.
fn tumbling_start(sw: &Swimmer, omega: f64, state: TumblingState) -> Result<(Matrix3<f64>, f64), AnalysisError> {
    let p = sw.params();
    if p.h != 0.0 {
        return Err(AnalysisError::NoTumbling { reason: "an axial field h != 0 lifts the swimmer out of the plane" });
    }
    if p.alpha <= 0.0 {
        return Err(AnalysisError::NoTumbling { reason: "alpha = 0: no spring to hold a planar joint angle" });
    }
    let delta = tumbling_delta(sw, omega).map_err(|_| AnalysisError::NoTumbling {
        reason: "no planar tumbling joint angle in [1e-3, pi) at the start frequency (a very stiff joint bends less than 1e-3 rad there: lower omega_start)",
    })?;
    let phase = tumbling_phase(sw, delta, omega, state)?; // beta - psi
    Ok((rot_x(std::f64::consts::PI) * rot_z(-phase), delta))
}

/// Tumbling, `omega_0`, the helical branches and the step-out, for `h = 0`.
///
/// ## What it solves
///
/// Relative equilibria `g(q_a, omega) = 0` of the reduced 4-DOF field of `sw`
/// ([`crate::analysis::SwimmerProblem`], regular exponential chart about
/// the current orientation), continued in `omega = Omega t_m`:
///
/// 1. planar tumbling (`theta = pi`, state A) from `settings.omega_start`
///    (lowered to where the joint bends by 0.05 rad if needed) upwards;
/// 2. on it the engine locates a branch point: the pitchfork `omega_0`
///    where tumbling loses stability (not given to it: found from the
///    test function `det [[f_x, f_p], [tau^T]]`);
/// 3. the second tumbling state T2 (state B) is continued too when it is
///    not part of the first run, and its branch points located the same way;
/// 4. [`crate::continuation::switch_branch`] starts both helical mirror
///    twins at every branch point ([`HelicalBranch::twin`] is the sign of `V_z`), and each is
///    continued to `settings.omega_max`, across as many charts as it needs;
/// 5. the step-out is the first loss of stability of the stable helical
///    branch ([`first_loss_of_stability`]): a Hopf point, a fold, or none up
///    to the search limit.
///
/// Every point carries the eigenvalues of `f_x` (units `1/t_m`), the number
/// of unstable ones and the observables (`V_z`, pitch, cone angles).
///
/// ## Settings
///
/// [`DiagramSettings`]: `omega_start` (> 0), `omega_max` (the search limit,
/// > `omega_start`; it bounds the work) and the engine settings, whose
/// `p_min`/`p_max` are set from these two.
///
/// ## Errors
///
/// [`AnalysisError`]: invalid settings, `h != 0` or no spring (no planar
/// tumbling: use [`crate::analysis::conic_diagram`]), or an engine failure.
///
/// ```
/// use nanoswim::analysis::{bifurcation_diagram, DiagramSettings, StepOut};
/// use nanoswim::model::{ModelVariant, Params, Swimmer};
/// let sw = Swimmer::new(Params::paper_simplified(0.4, 1.0)?, ModelVariant::PaperPrinted)?;
/// let d = bifurcation_diagram(&sw, &DiagramSettings { omega_max: 60.0, ..Default::default() })?;
/// // the printed coefficient a_3 gives a Hopf step-out, after omega_0
/// assert!(matches!(d.step_out, StepOut::Hopf { .. }));
/// assert!(d.step_out.omega().unwrap() > d.omega_0.as_ref().unwrap().point.omega);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn bifurcation_diagram(sw: &Swimmer, settings: &DiagramSettings) -> Result<Diagram, AnalysisError> {
    let mut cs = settings.validate()?;
    // start slow enough that tumbling exists: a very soft joint (or a long
    // tail) bends past delta ~ pi already at small omega; the explicit
    // omega(delta) of tumbling at delta = 0.05 bounds the start from above,
    // and half the closed-form omega_0 too. A very stiff joint (or a short
    // tail) bends little at small omega: the start is raised to where
    // tumbling bends the joint by 2e-3 rad, if tumbling exists there.
    let tw = |d: f64| crate::branches::tumbling_omega::<f64>(sw, d).ok().filter(|w| w.is_finite() && *w > 0.0);
    let mut omega_start = settings.omega_start;
    if let Some(w) = tw(0.05) {
        omega_start = omega_start.min(w);
    }
    if let Ok(j) = crate::branches::omega_0(sw) {
        omega_start = omega_start.min(0.5 * j.omega);
    }
    if let Some(w) = tw(2e-3).filter(|&w| tumbling_phase(sw, 2e-3, w, TumblingState::A).is_ok()) {
        omega_start = omega_start.max(w);
    }
    cs.p_min = cs.p_min.min(0.5 * omega_start);
    let (q0, d0) = tumbling_start(sw, omega_start, TumblingState::A)?;
    let (chart, start) = start_from_guess(sw, &q0, d0, omega_start, &cs)?;
    let tumbling = continue_branch(sw, chart, start, &cs)?;
    let tumbling_2 = second_tumbling(sw, omega_start, &tumbling, &cs);
    let omega_0 = tumbling
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::BranchPoint && b.unstable_before == Some(0))
        .cloned();
    let mut helical = Vec::new();
    let points_of = |t: &SwimmerBranch, k: u8| t.bifurcations.iter().filter(|b| b.kind == BifurcationKind::BranchPoint).map(move |b| (k, b.clone())).collect::<Vec<_>>();
    let mut branch_points = points_of(&tumbling, 1);
    if let Some(t2) = &tumbling_2 {
        branch_points.extend(points_of(t2, 2));
    }
    for (from_tumbling, bp) in &branch_points {
        let problem = super::problem::SwimmerProblem::new(*sw, bp.chart);
        for side in [Side::Positive, Side::Negative] {
            let start = match switch_branch(&problem, &bp.raw, &cs, side) {
                Ok(s) => s,
                Err(_) => continue,
            };
            let mut s = cs.clone();
            s.p_min = s.p_min.min(bp.point.omega * 0.5);
            // continue towards larger omega first: flip the direction if needed
            let start = if start.tangent_p < 0.0 {
                crate::continuation::StartPoint { tangent_x: -start.tangent_x, tangent_p: -start.tangent_p, ..start }
            } else {
                start
            };
            let branch = continue_branch(sw, bp.chart, start, &s)?;
            let twin = if branch.points.first().map_or(0.0, |p| p.vz) >= 0.0 { 1 } else { -1 };
            helical.push(HelicalBranch { twin, from_omega: bp.point.omega, from_tumbling: *from_tumbling, branch });
        }
    }
    let mut d = Diagram {
        tumbling,
        tumbling_2,
        helical,
        omega_0,
        step_out: StepOut::NotFound { search_limit: 0.0 },
        search_limit: 0.0,
        search_reason: SearchReason::NoStableBranch,
    };
    d.search_limit = std::iter::once(&d.tumbling)
        .chain(d.tumbling_2.iter())
        .chain(d.helical.iter().map(|h| &h.branch))
        .flat_map(|b| b.points.iter().map(|p| p.omega))
        .fold(0.0, f64::max);
    if let Some(h) = d.stable_helical() {
        let (step_out, limit, reason) = step_out_search(sw, &h.branch, settings.search_max);
        d.step_out = step_out;
        d.search_limit = d.search_limit.max(limit);
        d.search_reason = reason;
    } else {
        d.step_out = StepOut::NotFound { search_limit: d.search_limit };
    }
    if let StopReason::Error(e) = &d.tumbling.stop {
        if d.tumbling.points.len() < 2 {
            return Err(AnalysisError::Continuation(e.clone()));
        }
    }
    Ok(d)
}

/// The second tumbling state (B) continued from `omega_start`, unless its
/// start lies on `tumbling` (state A continued through the fold where the two
/// meet) or it cannot be started (it does not exist there, or the start
/// does not converge: then the diagram simply has no second state).
fn second_tumbling(sw: &Swimmer, omega_start: f64, tumbling: &SwimmerBranch, cs: &ContinuationSettings) -> Option<SwimmerBranch> {
    let (q0, d0) = tumbling_start(sw, omega_start, TumblingState::B).ok()?;
    // A went round the fold into B if one of its points is a state-B point
    // (its orientation that of the closed-form state B at its own delta and
    // omega) well away from the fold, where A and B differ
    let closed = |p: &super::branch::SwimmerPoint, state| {
        tumbling_phase(sw, p.delta, p.omega, state).ok().map(|ph| (p.rotation - rot_x(std::f64::consts::PI) * rot_z(-ph)).norm())
    };
    let on_a = tumbling.points.iter().any(|p| match (closed(p, TumblingState::B), closed(p, TumblingState::A)) {
        (Some(to_b), Some(to_a)) => to_b < 1e-6 && to_a > 0.1,
        _ => false,
    });
    if on_a {
        return None;
    }
    let (chart, start) = start_from_guess(sw, &q0, d0, omega_start, cs).ok()?;
    continue_branch(sw, chart, start, cs).ok().filter(|b| b.points.len() >= 2)
}

/// The step-out of the stable helical branch `branch` (`h = 0`, born at
/// `omega_0`): the first loss of stability on the continued branch
/// ([`first_loss_of_stability`]); a Hopf point there is then located on the
/// closed-form branch ([`super::helical::locate_hopf`], `Delta_3 = 0`). If the
/// continued branch stays stable, the search goes on along the closed-form
/// branch from its last `delta` to `omega = search_max` (at the joint angles
/// `|delta| = 10^(-k/16)`, integer `k`, below the last continued one: a fixed
/// grid, 16 per decade; eigenvalues of the exact Jacobian), and stops early at
/// `omega >= 1e4` once, over the last decade, the largest real part follows
/// the derived law `-C/omega^2` of [`crate::branches::weak_pair`] (`C > 0`)
/// to the accuracy of its next order ([`crate::branches::WeakPairExpansion::follows`])
/// with the rounding level below half of it: the asymptotic regime, stable
/// beyond. Where the expansion is not available (other drag, printed at `eta != 1`) the
/// rule is that `omega^2 max Re lambda` has settled to a negative constant
/// (2 % over a decade). A real
/// part within the rounding level of the balanced Jacobian
/// (`64 eps ||f_x||_F`) ends the search as [`SearchReason::Precision`]
/// (no sign, hence no step-out, is read from it).
/// Returns the step-out, the largest `omega` covered and the reason.
pub fn step_out_search(sw: &Swimmer, branch: &SwimmerBranch, search_max: f64) -> (StepOut, f64, SearchReason) {
    use super::helical::{locate_hopf, HelicalLinearization};
    use crate::branches::Twin;
    let twin = Twin::Plus; // h = 0: the twins are mirror images, same stability
    let found = first_loss_of_stability(branch);
    let continued_max = branch.points.iter().map(|p| p.omega).fold(0.0, f64::max);
    match found {
        StepOut::Hopf { omega, delta, imag, l1, located, accuracy } => {
            // bracket Delta_3 around the continuation's estimate
            let d3 = |d: f64| HelicalLinearization::new(sw, d, twin).map(|l| l.hurwitz().0).unwrap_or(f64::NAN);
            let mut eps = 1e-4;
            while eps < 0.3 {
                let (lo, hi) = (delta * (1.0 - eps), delta * (1.0 + eps));
                if d3(lo) * d3(hi) < 0.0 {
                    if let Ok(hp) = locate_hopf(sw, twin, lo, hi) {
                        if (hp.omega - omega).abs() <= 0.05 * omega {
                            let s = StepOut::Hopf { omega: hp.omega, delta: hp.delta, imag: hp.imag, l1, located: true, accuracy: hp.accuracy };
                            return (s, continued_max, SearchReason::Found);
                        }
                    }
                    break;
                }
                eps *= 2.0;
            }
            (StepOut::Hopf { omega, delta, imag, l1, located, accuracy }, continued_max, SearchReason::Found)
        }
        s @ StepOut::Fold { .. } => (s, continued_max, SearchReason::Found),
        StepOut::NotFound { search_limit } => {
            let Some(last) = branch.points.iter().max_by(|a, b| a.omega.total_cmp(&b.omega)) else {
                return (StepOut::NotFound { search_limit }, search_limit, SearchReason::NoStableBranch);
            };
            if !last.stable() || last.euler.gimbal_locked {
                return (StepOut::NotFound { search_limit }, search_limit, SearchReason::Bound);
            }
            // the joint angles of a fixed grid, |delta_k| = 10^(-k/16), below the
            // last continued one: the samples (hence the bound reached and the
            // reason) do not depend on where the continuation put its points
            let k0 = (-16.0 * last.delta.abs().log10()).floor() as i32 + 1;
            let mut prev: Option<HelicalLinearization> = HelicalLinearization::new(sw, last.delta, twin).ok();
            let mut history: Vec<f64> = Vec::new(); // omega^2 max Re lambda
            let expansion = crate::branches::weak_pair(sw).ok();
            let mut follows: Vec<bool> = Vec::new();
            let mut reached = search_limit;
            for k in k0..k0 + 400 {
                let d = last.delta.signum() * 10f64.powf(-f64::from(k) / 16.0);
                let Ok(l) = HelicalLinearization::new(sw, d, twin) else { break };
                if l.omega > search_max {
                    break;
                }
                let ev = l.eigenvalues();
                let top = ev[3].re;
                // rounding level of the eigenvalues of the balanced Jacobian
                let floor = 64.0 * f64::EPSILON * l.balanced().norm();
                if top.abs() <= floor {
                    return (StepOut::NotFound { search_limit: reached }, reached, SearchReason::Precision);
                }
                if top > 0.0 {
                    // lost stability between prev and l: a complex pair is a Hopf, a real root a fold
                    let p = prev.unwrap_or(l);
                    if ev[3].im != 0.0 {
                        if let Ok(hp) = locate_hopf(sw, twin, p.delta, l.delta) {
                            let s = StepOut::Hopf { omega: hp.omega, delta: hp.delta, imag: hp.imag, l1: None, located: true, accuracy: hp.accuracy };
                            return (s, hp.omega, SearchReason::Found);
                        }
                    }
                    let s = StepOut::Fold { omega: 0.5 * (p.omega + l.omega), delta: 0.5 * (p.delta + l.delta), located: false, accuracy: 0.5 * (l.omega - p.omega).abs() };
                    return (s, l.omega, SearchReason::Found);
                }
                reached = reached.max(l.omega);
                history.push(l.omega * l.omega * top);
                // the derived law (C > 0: stable): the computed real part agrees
                // with -C/omega^2 to its next order, above the rounding level
                follows.push(expansion.is_some_and(|e| e.c > 0.0 && floor < 0.5 * e.re(l.omega).abs() && e.follows(l.omega, top, floor)));
                let n = history.len();
                if l.omega >= 1e4 && n > 16 {
                    let settled = match expansion {
                        Some(_) => follows[n - 17..].iter().all(|&f| f),
                        None => {
                            let (c_now, c_then) = (history[n - 1], history[n - 17]);
                            c_now < 0.0 && ((c_now - c_then) / c_then).abs() < 0.02
                        }
                    };
                    if settled {
                        return (StepOut::NotFound { search_limit: reached }, reached, SearchReason::Asymptotic);
                    }
                }
                prev = Some(l);
            }
            (StepOut::NotFound { search_limit: reached }, reached, SearchReason::Bound)
        }
    }
}
