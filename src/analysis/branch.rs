//! Continuation of one branch of synchronous states of the swimmer, with
//! observables and stability at every point, across as many orientation
//! charts as the branch needs.

use super::error::AnalysisError;
use super::problem::SwimmerProblem;
use crate::branches::observables::observables;
use crate::continuation::{
    criticality_of, first_lyapunov_coefficient, Bifurcation, BifurcationKind, BranchWarning, Continuation, ContinuationError, ContinuationSettings,
    HopfInfo, StartPoint, StopReason, Weights,
};
use crate::model::chart::{so3_right_jacobian_inv, EulerAngles};
use crate::model::{ExpChart, Swimmer};
use nalgebra::{Complex, Const, Matrix3, Vector3, Vector4};

/// One point of a swimmer branch: a synchronous motion at frequency `omega`.
#[derive(Debug, Clone, PartialEq)]
pub struct SwimmerPoint {
    /// `omega = Omega t_m`.
    pub omega: f64,
    /// Head orientation relative to the rotating frame.
    pub rotation: Matrix3<f64>,
    /// Its ZXZ angles `(beta, theta, psi)` (gimbal lock flagged; then `beta` is the planar phase `beta - psi`).
    pub euler: EulerAngles,
    /// Joint angle `delta` (rad).
    pub delta: f64,
    /// Eigenvalues of the Jacobian of the vector field (chart-independent at an equilibrium), units `1/t_m`.
    pub eigenvalues: [Complex<f64>; 4],
    /// Number of eigenvalues with positive real part.
    pub n_unstable: usize,
    /// `t_m V_z / l_1`.
    pub vz: f64,
    /// `Delta z / l_1 = 2 pi V_z / omega`.
    pub pitch: f64,
    /// Cone angle of the head, `gamma_1` (rad).
    pub gamma1: f64,
    /// Cone angle of the tail, `gamma_2` (rad).
    pub gamma2: f64,
}

impl SwimmerPoint {
    /// Linearly stable (no eigenvalue with positive real part).
    pub fn stable(&self) -> bool {
        self.n_unstable == 0
    }
    /// `q_a = (beta, theta, psi, delta)` (at the gimbal lock with `psi = 0`).
    pub fn euler_state(&self) -> Vector4<f64> {
        Vector4::new(self.euler.first, self.euler.theta, self.euler.psi, self.delta)
    }
}

/// A located bifurcation on a swimmer branch.
#[derive(Debug, Clone)]
pub struct SwimmerBifurcation {
    /// Fold, branch point or Hopf.
    pub kind: BifurcationKind,
    /// The point (state, stability, observables).
    pub point: SwimmerPoint,
    /// Unstable eigenvalues before / after, along the continuation direction.
    pub unstable_before: Option<usize>,
    /// See `unstable_before`.
    pub unstable_after: Option<usize>,
    /// Hopf frequency (units `1/t_m`) and first Lyapunov coefficient
    /// (`raw.hopf`). `l1`'s magnitude depends on the coordinates (it scales
    /// with `1/|q|²`, `⟨q, q⟩ = 1`); a Hopf point is therefore expressed in
    /// the exponential chart centred at it (`chart`, `u = 0`: the state is the
    /// body-frame rotation vector and `delta`) and `l1` computed there, so
    /// that it does not depend on the chart the continuation was in.
    pub hopf: Option<HopfInfo>,
    /// The engine's record (in the chart `chart`), for branch switching; a
    /// Hopf point's state, tangent (unit in the engine's weighted norm) and
    /// `l1` in the chart centred at it.
    pub raw: Bifurcation<Const<4>>,
    /// The chart `raw` is expressed in.
    pub chart: ExpChart,
}

/// A continued branch of synchronous motions.
#[derive(Debug, Clone)]
pub struct SwimmerBranch {
    /// Points in continuation order.
    pub points: Vec<SwimmerPoint>,
    /// Located bifurcations in order.
    pub bifurcations: Vec<SwimmerBifurcation>,
    /// What the engine could not verify along the branch, in order
    /// ([`crate::continuation::BranchWarning`]; parameter values in `omega`).
    pub warnings: Vec<BranchWarning>,
    /// Why the continuation ended.
    pub stop: StopReason,
    /// Number of orientation charts used.
    pub charts: usize,
    /// The branch is a closed curve: the continuation came back to its start
    /// (and stopped there).
    pub closed: bool,
}

fn point(sw: &Swimmer, chart: &ExpChart, x: &Vector4<f64>, omega: f64, ev: Option<&nalgebra::Vector4<Complex<f64>>>, n_unstable: usize) -> Result<SwimmerPoint, AnalysisError> {
    let q = chart.rotation(&Vector3::new(x[0], x[1], x[2]));
    let euler = EulerAngles::from_rotation(&q);
    let qa = Vector4::new(euler.first, euler.theta, euler.psi, x[3]);
    // the observables take omega explicitly (the swimmer's own omega is not used)
    let obs = observables(sw, &qa, omega)?;
    let eigenvalues = match ev {
        Some(e) => [e[0], e[1], e[2], e[3]],
        None => [Complex::new(f64::NAN, 0.0); 4],
    };
    Ok(SwimmerPoint { omega, rotation: q, euler, delta: x[3], eigenvalues, n_unstable, vz: obs.vz, pitch: obs.pitch, gamma1: obs.gamma1, gamma2: obs.gamma2 })
}

/// The state tangent `(du, d delta)` at `x` (in `problem`'s chart) in the chart
/// centred at `x`: `du_new = J_r(u) du_old`.
fn recentred_tangent(x: &Vector4<f64>, tx: &Vector4<f64>) -> Result<Vector4<f64>, AnalysisError> {
    let u = Vector3::new(x[0], x[1], x[2]);
    let jr = so3_right_jacobian_inv(&u).try_inverse().ok_or(AnalysisError::Model(crate::model::ModelError::Singular { reason: "chart Jacobian" }))?;
    let du = jr * Vector3::new(tx[0], tx[1], tx[2]);
    Ok(Vector4::new(du[0], du[1], du[2], tx[3]))
}

/// The Hopf point `b` (with `h`) in the chart centred at it: the state
/// `(0, delta)`, the tangent renormalised in `w`, and `l1` (with its
/// criticality) recomputed there (see [`SwimmerBifurcation::hopf`]; the
/// engine's value where that fails).
fn centred_hopf(problem: &SwimmerProblem, w: &Weights<Const<4>>, b: &Bifurcation<Const<4>>, h: HopfInfo) -> Result<(ExpChart, Bifurcation<Const<4>>), AnalysisError> {
    let (centred, x) = problem.recentred(&b.x);
    let tx = recentred_tangent(&b.x, &b.tangent_x)?;
    let n = w.norm(&tx, b.tangent_p);
    let hopf = match first_lyapunov_coefficient(&centred, &x, b.p, h.omega) {
        Ok(l1) => HopfInfo { l1: Some(l1), criticality: Some(criticality_of(l1)), ..h },
        Err(_) => h,
    };
    let raw = Bifurcation { x, tangent_x: tx / n, tangent_p: b.tangent_p / n, hopf: Some(hopf), ..b.clone() };
    Ok((centred.chart, raw))
}

/// Continue from `start` (in `chart`) with `settings`, re-centring the chart
/// whenever the branch leaves the ball `|u| <` [`super::problem::CHART_RADIUS`], until the
/// parameter bound, `settings.max_steps` points in all, or an error.
pub fn continue_branch(
    sw: &Swimmer,
    chart: ExpChart,
    start: StartPoint<Const<4>>,
    settings: &ContinuationSettings,
) -> Result<SwimmerBranch, AnalysisError> {
    settings.validate()?;
    let mut problem = SwimmerProblem::new(*sw, chart);
    let mut start = start;
    let mut out = SwimmerBranch { points: Vec::new(), bifurcations: Vec::new(), warnings: Vec::new(), stop: StopReason::MaxSteps, charts: 1, closed: false };
    let mut remaining = settings.max_steps;
    let mut farthest = 0.0f64;
    loop {
        let mut s = settings.clone();
        s.max_steps = remaining.max(1);
        let mut cont = Continuation::from_start(&problem, &start, s)?;
        let mut last: Option<crate::continuation::Point<Const<4>>> = None;
        let mut taken = 0usize;
        let mut stop = None;
        while let Some(item) = cont.next_point() {
            let p = match item {
                Ok(p) => p,
                Err(e) => {
                    stop = Some(StopReason::Error(e));
                    break;
                }
            };
            out.warnings.extend(p.warnings.iter().cloned());
            for b in &p.bifurcations {
                let nu = b.unstable_after.unwrap_or(0);
                let (chart, raw) = match b.hopf {
                    Some(h) => centred_hopf(&problem, cont.weights(), b, h)?,
                    None => (problem.chart, b.clone()),
                };
                out.bifurcations.push(SwimmerBifurcation {
                    kind: b.kind,
                    point: point(sw, &chart, &raw.x, raw.p, raw.eigenvalues.as_ref(), nu)?,
                    unstable_before: b.unstable_before,
                    unstable_after: b.unstable_after,
                    hopf: raw.hopf,
                    raw,
                    chart,
                });
            }
            // the first point of a continued run repeats the last one
            if taken > 0 || out.points.is_empty() {
                let (ev, nu) = match &p.stability {
                    Some(st) => (Some(st.eigenvalues()?), st.n_unstable),
                    None => (None, 0),
                };
                out.points.push(point(sw, &problem.chart, &p.x, p.p, ev, nu)?);
            }
            taken += 1;
            last = Some(p);
            if closes_loop(&out.points, &mut farthest) {
                out.closed = true;
                stop = Some(StopReason::MaxSteps);
                break;
            }
        }
        let stop = stop.or_else(|| cont.stop_reason().cloned()).unwrap_or(StopReason::MaxSteps);
        remaining = remaining.saturating_sub(taken.saturating_sub(1));
        let left_chart = matches!(&stop, StopReason::Error(ContinuationError::Domain(m)) if m.contains("chart"));
        if let (true, true, Some(last)) = (left_chart, remaining > 0, last.as_ref().filter(|_| taken > 1)) {
            let x = last.x;
            let tx = recentred_tangent(&x, &last.tangent_x)?;
            let (np, nx) = problem.recentred(&x);
            problem = np;
            start = StartPoint::new(nx, last.p, tx, last.tangent_p);
            out.charts += 1;
            continue;
        }
        if stop == StopReason::ParameterBound {
            // the engine keeps the first point past the bound: a swimmer branch ends inside it
            if let Some(last) = out.points.last() {
                if last.omega < settings.p_min || last.omega > settings.p_max {
                    out.points.pop();
                }
            }
        }
        out.stop = stop;
        return Ok(out);
    }
}

/// Distance between two synchronous states, `|d omega| + |d delta| + |d Q|_F`,
/// minimised over the two descriptions of one physical state: `(Q, delta)` and
/// `(Q R_x(pi), -delta)` (turning the body frame over about the head axis
/// flips the joint axis and the sign of the joint angle).
pub(crate) fn state_distance(a: &SwimmerPoint, b: &SwimmerPoint) -> f64 {
    let flip = crate::model::chart::rot_x(std::f64::consts::PI);
    let same = (a.delta - b.delta).abs() + (a.rotation - b.rotation).norm();
    let flipped = (a.delta + b.delta).abs() + (a.rotation - b.rotation * flip).norm();
    (a.omega - b.omega).abs() + same.min(flipped)
}

/// True once the newest point is back at the first one after the branch has
/// been far away (more than 20 steps of the current size): the branch is a
/// closed curve and continuing would go round it again.
fn closes_loop(points: &[SwimmerPoint], farthest: &mut f64) -> bool {
    let n = points.len();
    if n < 3 {
        return false;
    }
    let (first, last, prev) = (&points[0], &points[n - 1], &points[n - 2]);
    let step = state_distance(last, prev);
    let back = state_distance(last, first);
    *farthest = farthest.max(back);
    n > 10 && *farthest > 20.0 * step && back < 1.5 * step
}

/// Start data for [`continue_branch`] from an approximate equilibrium:
/// Newton at fixed `omega` in a chart centred at the guess, direction `+omega`
/// or `-omega`. `rotation` must be a rotation matrix
/// ([`crate::model::ModelError::NotARotation`] otherwise).
pub fn start_from_guess(
    sw: &Swimmer,
    rotation: &Matrix3<f64>,
    delta: f64,
    omega: f64,
    settings: &ContinuationSettings,
) -> Result<(ExpChart, StartPoint<Const<4>>), AnalysisError> {
    crate::model::error::check_rotation(rotation)?;
    let chart = ExpChart::new(*rotation);
    let problem = SwimmerProblem::new(*sw, chart);
    let mut c = Continuation::new(&problem, &Vector4::new(0.0, 0.0, 0.0, delta), omega, settings.clone())?;
    let first = match c.next_point() {
        Some(Ok(p)) => p,
        Some(Err(e)) => return Err(e.into()),
        None => return Err(AnalysisError::Continuation(ContinuationError::StartOffBranch { p: omega, residual: f64::NAN })),
    };
    Ok((chart, StartPoint::new(first.x, first.p, first.tangent_x, first.tangent_p)))
}
