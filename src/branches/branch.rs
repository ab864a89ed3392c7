//! Branches of synchronous solutions as values.
//!
//! Naming (see `docs/branches.md`):
//!
//! * `Tumbling { state: A | B }`: planar tumbling, `h = 0` only.
//! * `Helical { index, twin }`, written `{index twin}` as in the paper (`{1+}`,
//!   `{2-}`). For `h = 0` the helical existence set
//!   `X(delta) = omega(delta)^2 - u(delta)^2 >= 0` in `0 < delta < pi` splits
//!   into intervals ("components"); `index` numbers them by increasing `delta`
//!   (component 1 starts near `delta = 0`, where `omega -> infinity`, and ends
//!   at the junction with tumbling, `omega_0`; component 2, when it exists, is
//!   the branch that appears at small `alpha`). Both twins share the
//!   components. For `h != 0` `index` numbers the roots `delta` of the scalar
//!   equation at each `omega` by increasing `delta`.
//!
//! A [`BranchPoint`] carries the Euler state, the regular-chart point (about
//! [`ExpChart::planar`]), the angles and the observables.

use super::coefficients::Coefficients;
use super::conic::{scalar_equation_scaled, ConicTrial};
use super::error::{check_delta, check_finite, check_positive, BranchError};
use super::helical::{HelicalClosedForm, Twin};
use super::observables::observables;
use super::solve::{find_roots_in_scaled, RootTolerance};
use super::tumbling::{require_planar, root, tumbling_delta, tumbling_omega, tumbling_phase, TumblingState, DELTA_MAX, DELTA_MIN};
use crate::model::{euler_to_regular, ExpChart, ModelVariant, Params, Swimmer, Units};
use nalgebra::Vector4;
use std::f64::consts::PI;

/// Which family and member a branch is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BranchKind {
    /// Planar tumbling, `theta = pi`.
    Tumbling {
        /// Root of `sin(psi - beta) = omega r_zz`.
        state: TumblingState,
    },
    /// Spatial helical swimming.
    Helical {
        /// 1, 2, ... (see the module documentation).
        index: usize,
        /// Mirror twin `s_psi`.
        twin: Twin,
    },
}

impl BranchKind {
    /// `"tumbling A"`, `"{1} (s_psi = +1)"`, ...: the closed-form label,
    /// naming the twin by its internal sign `s_psi`. Outputs name a helical
    /// branch by the sign of its `V_z` instead (`{1+}` swims towards `+z`,
    /// see `docs/conventions.md`), which needs the branch's points.
    pub fn name(&self) -> String {
        match self {
            BranchKind::Tumbling { state } => format!("tumbling {:?}", state),
            BranchKind::Helical { index, twin } => format!("{{{}}} (s_psi = {}1)", index, twin.symbol()),
        }
    }
}

/// One synchronous state on a branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchPoint {
    /// Field frequency `omega = Omega t_m`.
    pub omega: f64,
    /// Euler state `q_a = (beta, theta, psi, delta)` (rad). At tumbling the
    /// chart is locked: `psi = 0` and `beta` is the planar phase `beta - psi`.
    pub qa: Vector4<f64>,
    /// The same state in exponential coordinates about [`ExpChart::planar`]
    /// (`(u_1, u_2, u_3, delta)`, regular at `theta = pi`).
    pub regular: Vector4<f64>,
    /// Joint angle `delta` (rad).
    pub delta: f64,
    /// `theta` (rad); `pi` for tumbling.
    pub theta: f64,
    /// `psi` (rad); 0 by convention for tumbling.
    pub psi: f64,
    /// `beta` (rad); for tumbling the planar phase `beta - psi`.
    pub beta: f64,
    /// `t_m V_z / l_1`.
    pub vz: f64,
    /// `Delta z / l_1 = 2 pi V_z / omega`.
    pub pitch: f64,
    /// Cone angle of the head, `acos(S_t S_p)` (rad).
    pub gamma1: f64,
    /// Cone angle of the tail, `acos(S_t sin(psi + delta))` (rad).
    pub gamma2: f64,
}

impl BranchPoint {
    /// Build a point from an equilibrium state at frequency `omega`.
    pub fn from_state(sw: &Swimmer, qa: Vector4<f64>, omega: f64) -> Result<Self, BranchError> {
        for v in qa.iter() {
            check_finite("state", *v)?;
        }
        let o = observables(sw, &qa, omega)?;
        Ok(BranchPoint {
            omega,
            qa,
            regular: euler_to_regular(&ExpChart::planar(), &qa),
            delta: qa[3],
            theta: qa[1],
            psi: qa[2],
            beta: qa[0],
            vz: o.vz,
            pitch: o.pitch,
            gamma1: o.gamma1,
            gamma2: o.gamma2,
        })
    }

    /// Frequency, speed and pitch in physical units (see [`PhysicalPoint`]).
    pub fn in_units(&self, units: &Units) -> PhysicalPoint {
        PhysicalPoint { f_hz: units.hz(self.omega), vz_um_s: units.um_per_s(self.vz), pitch_um: units.um(self.pitch) }
    }
}

/// A [`BranchPoint`]'s observables in physical units ([`BranchPoint::in_units`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicalPoint {
    /// Field frequency `f = omega / (2 pi t_m)` (Hz).
    pub f_hz: f64,
    /// Swimming speed `V_z` (um/s, signed).
    pub vz_um_s: f64,
    /// Distance travelled per field cycle, `Delta z` (um per cycle, signed).
    pub pitch_um: f64,
}

/// A branch: a kind, the model it belongs to, and its points (ascending `omega`).
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// Which branch.
    pub kind: BranchKind,
    /// Parameters (`params.omega` is irrelevant: each point has its own).
    pub params: Params,
    /// Model variant.
    pub variant: ModelVariant,
    /// Points, ascending in `omega`.
    pub points: Vec<BranchPoint>,
}

impl Branch {
    /// The model at frequency `omega`.
    pub fn swimmer_at(&self, omega: f64) -> Result<Swimmer, BranchError> {
        Ok(Swimmer::new(self.params.with_omega(omega), self.variant)?)
    }
}

fn omega_grid(range: (f64, f64), n: usize) -> Result<Vec<f64>, BranchError> {
    let (a, b) = range;
    check_positive("omega_range.0", a)?;
    check_positive("omega_range.1", b)?;
    if b < a || n == 0 {
        return Err(BranchError::InvalidInput { name: "omega_range", value: b, reason: "need 0 < start <= end and n >= 1" });
    }
    if n > super::solve::MAX_GRID {
        return Err(BranchError::InvalidInput { name: "n", value: n as f64, reason: "at most MAX_GRID = 1e6 samples" });
    }
    Ok((0..n).map(|i| if n == 1 { a } else { a + (b - a) * i as f64 / (n - 1) as f64 }).collect())
}

/// The tumbling point of `state` at frequency `omega` (`h = 0`):
/// `delta` from [`tumbling_delta`], `q_a = (beta - psi, pi, 0, delta)`.
pub fn tumbling_point(sw: &Swimmer, omega: f64, state: TumblingState) -> Result<BranchPoint, BranchError> {
    let delta = tumbling_delta(sw, omega)?;
    let phase = tumbling_phase(sw, delta, omega, state)?;
    BranchPoint::from_state(sw, Vector4::new(phase, PI, 0.0, delta), omega)
}

/// The tumbling branch of `state` sampled at `n` frequencies in `omega_range`;
/// frequencies where tumbling does not exist are skipped.
pub fn tumbling_branch(sw: &Swimmer, state: TumblingState, omega_range: (f64, f64), n: usize) -> Result<Branch, BranchError> {
    require_planar(sw)?;
    let mut points = Vec::new();
    for w in omega_grid(omega_range, n)? {
        match tumbling_point(sw, w, state) {
            Ok(p) => points.push(p),
            Err(BranchError::OutOfDomain { .. }) => {}
            Err(e) => return Err(e),
        }
    }
    Ok(Branch { kind: BranchKind::Tumbling { state }, params: *sw.params(), variant: sw.variant(), points })
}

/// The closed-form helical point (`h = 0`) at joint angle `delta`, twin `twin`:
/// `omega = omega(delta)` and the state of [`HelicalClosedForm`]. Fails when an
/// existence condition is violated.
pub fn helical_point_at_delta(sw: &Swimmer, delta: f64, twin: Twin) -> Result<BranchPoint, BranchError> {
    let cf = HelicalClosedForm::<f64>::new(sw, delta, twin)?;
    if !cf.exists() {
        return Err(BranchError::OutOfDomain { condition: "|K| <= 1 and |alpha delta/(omega r_dz)| <= 1", name: "delta", value: delta });
    }
    let omega = cf.omega();
    BranchPoint::from_state(sw, cf.state(), omega)
}

/// A junction of a helical component with planar tumbling (`theta = pi`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Junction {
    /// Joint angle there (rad).
    pub delta: f64,
    /// `omega` there: helical `omega(delta)` (equal to tumbling's `alpha delta / r_dz`).
    pub omega: f64,
    /// Tumbling's `omega(delta) = alpha delta / r_dz` at the same `delta`.
    pub omega_tumbling: f64,
}

/// One interval of the helical existence set in `delta` (`h = 0`).
#[derive(Debug, Clone, PartialEq)]
pub struct HelicalComponent {
    /// Branch index (1, 2, ...).
    pub index: usize,
    /// Lower end in `delta` (rad).
    pub delta_lo: f64,
    /// Upper end in `delta` (rad).
    pub delta_hi: f64,
    /// Junctions with tumbling at the ends (ends at the scan limits
    /// `delta -> 0`, `delta -> pi` are not junctions).
    pub junctions: Vec<Junction>,
}

fn existence_margin(sw: &Swimmer, d: f64) -> f64 {
    match HelicalClosedForm::<f64>::new(sw, d, Twin::Plus) {
        Ok(cf) => cf.omega_sq - cf.u * cf.u,
        Err(_) => f64::NAN,
    }
}

fn junction_at(sw: &Swimmer, a: f64, b: f64) -> Result<Junction, BranchError> {
    let d = root(|d| existence_margin(sw, d), a, b)?;
    let cf = HelicalClosedForm::<f64>::new(sw, d, Twin::Plus)?;
    Ok(Junction { delta: d, omega: cf.omega(), omega_tumbling: tumbling_omega(sw, d)? })
}

/// The intervals of `delta` in `(0, pi)` where the helical solution exists
/// (`h = 0`): `X(delta) = omega(delta)^2 - u(delta)^2 >= 0` (equivalent to
/// both existence conditions), scanned on 1024 intervals of `[1e-3, pi - 1e-3]`
/// plus 48 geometric ones from `1e-9` up to `1e-3` (a very stiff joint,
/// `alpha >~ 500`, meets tumbling below `delta = 1e-3`); every positive local
/// minimum of the sampled `X` is minimised by golden section, so that a gap
/// narrower than the grid (the gap between components 1 and 2 is about
/// `3.5 alpha` wide for a soft joint) is not missed; then refined by root finding.
pub fn helical_components(sw: &Swimmer) -> Result<Vec<HelicalComponent>, BranchError> {
    require_planar(sw)?;
    const N_LOG: usize = 48;
    let mut ds: Vec<f64> = (0..N_LOG)
        .map(|i| DELTA_MIN * 1e-6f64.powf(1.0 - i as f64 / N_LOG as f64))
        .chain((0..=1024).map(|i| DELTA_MIN + (DELTA_MAX - DELTA_MIN) * i as f64 / 1024.0))
        .collect();
    let mut xs: Vec<f64> = ds.iter().map(|&d| existence_margin(sw, d)).collect();
    let mut gaps = Vec::new();
    for i in 1..ds.len() - 1 {
        if xs[i] > 0.0 && xs[i] <= xs[i - 1] && xs[i] <= xs[i + 1] {
            let m = super::optimum::golden_in_delta(|d| -existence_margin(sw, d), ds[i - 1], ds[i + 1]);
            let x = existence_margin(sw, m);
            if x < 0.0 {
                gaps.push((m, x));
            }
        }
    }
    for (m, x) in gaps {
        let k = ds.partition_point(|&d| d < m);
        ds.insert(k, m);
        xs.insert(k, x);
    }
    let n = ds.len() - 1;
    let mut comps = Vec::new();
    let mut i = 0;
    while i <= n {
        if !(xs[i] >= 0.0) {
            i += 1;
            continue;
        }
        let start = i;
        while i < n && xs[i + 1] >= 0.0 {
            i += 1;
        }
        let end = i;
        let mut junctions = Vec::new();
        let lo = if start > 0 && xs[start - 1].is_finite() {
            let j = junction_at(sw, ds[start - 1], ds[start])?;
            junctions.push(j);
            j.delta
        } else {
            ds[start]
        };
        let hi = if end < n && xs[end + 1].is_finite() {
            let j = junction_at(sw, ds[end], ds[end + 1])?;
            junctions.push(j);
            j.delta
        } else {
            ds[end]
        };
        comps.push(HelicalComponent { index: comps.len() + 1, delta_lo: lo, delta_hi: hi, junctions });
        i += 1;
    }
    Ok(comps)
}

/// `omega_0`: where helical branch 1 meets planar tumbling (`theta -> pi`),
/// `h = 0`. Errors if branch 1 has no junction.
pub fn omega_0(sw: &Swimmer) -> Result<Junction, BranchError> {
    helical_components(sw)?
        .first()
        .and_then(|c| c.junctions.first().copied())
        .ok_or(BranchError::NotAvailable { reason: "helical branch 1 does not meet tumbling" })
}

fn conic_point(sw: &Swimmer, delta: f64, omega: f64, twin: Twin) -> Result<BranchPoint, BranchError> {
    let t = ConicTrial::<f64>::new(sw, delta, omega, twin)?;
    if !t.theta_exists() {
        return Err(BranchError::OutOfDomain { condition: "|alpha delta/(omega r_dz)| <= 1", name: "omega", value: omega });
    }
    BranchPoint::from_state(sw, t.state(delta), omega)
}

/// All helical solutions at frequency `omega` with `0 < delta < pi`, both
/// twins, labelled as in the module documentation.
///
/// `h = 0`: in each component, every root of `omega(delta) = omega` (via the
/// scalar equation `omega^2 P^2 + K^2 - 1 = 0`), states from the closed forms.
/// A component that folds in `omega` (the spheroid-drag swimmer's component 1
/// below its step-out fold) gives several states with the same label, in
/// ascending `delta`.
/// `h != 0`: the roots of `sin^2(theta) E(delta, omega) = 0` ([`super::conic`]).
pub fn helical_at(sw: &Swimmer, omega: f64) -> Result<Vec<(BranchKind, BranchPoint)>, BranchError> {
    check_positive("omega", omega)?;
    check_positive("alpha", sw.params().alpha)?;
    if sw.params().h == 0.0 {
        return helical_states_in(sw, omega, &helical_components(sw)?);
    }
    let tol = RootTolerance::default();
    let mut out = Vec::new();
    for twin in Twin::BOTH {
        let roots = find_roots_in_scaled(|d| scalar_equation_scaled(sw, d, omega, twin), DELTA_MIN, DELTA_MAX, 512, tol)?;
        let mut index = 0;
        for d in roots {
            if let Ok(p) = conic_point(sw, d, omega, twin) {
                index += 1;
                out.push((BranchKind::Helical { index, twin }, p));
            }
        }
    }
    Ok(out)
}

/// The `h = 0` part of [`helical_at`] with the existence components given
/// (they do not depend on `omega`: one scan of [`helical_components`] serves
/// many frequencies): in each component every root `delta` of
/// `omega^2 P^2 + K^2 - 1 = 0` (256 scan intervals, and below the scan's
/// first interval where component 1 reaches `delta -> 0`, `omega ~ 6/delta`),
/// ascending in `delta`, both twins.
pub fn helical_states_in(sw: &Swimmer, omega: f64, comps: &[HelicalComponent]) -> Result<Vec<(BranchKind, BranchPoint)>, BranchError> {
    check_positive("omega", omega)?;
    let tol = RootTolerance::default();
    let mut out = Vec::new();
    for comp in comps {
        let eq = |d: f64| scalar_equation_scaled(sw, d, omega, Twin::Plus);
        let mut roots = find_roots_in_scaled(eq, comp.delta_lo, comp.delta_hi, 256, tol)?;
        if comp.index == 1 && comp.delta_lo < 2.0 * DELTA_MIN {
            // component 1 reaches delta -> 0 (omega ~ 6/delta): below the scan limit
            let lo = comp.delta_lo.min(DELTA_MIN);
            roots.extend(find_roots_in_scaled(eq, 1e-3 * lo, lo, 64, tol)?);
        }
        roots.sort_by(f64::total_cmp);
        roots.dedup_by(|a, b| (*a - *b).abs() <= 1e-12);
        for d in roots {
            for twin in Twin::BOTH {
                if let Ok(p) = helical_point_at_delta(sw, d, twin) {
                    out.push((BranchKind::Helical { index: comp.index, twin }, p));
                }
            }
        }
    }
    Ok(out)
}

/// The helical point of one branch at `omega`, if it exists there: where the
/// branch's component folds in `omega`, the root of smallest `delta`
/// ([`helical_at`] gives them all).
pub fn helical_point(sw: &Swimmer, omega: f64, index: usize, twin: Twin) -> Result<BranchPoint, BranchError> {
    helical_at(sw, omega)?
        .into_iter()
        .find(|(k, _)| *k == BranchKind::Helical { index, twin })
        .map(|(_, p)| p)
        .ok_or(BranchError::OutOfDomain { condition: "helical branch exists", name: "omega", value: omega })
}

/// All helical branches sampled at `n` frequencies in `omega_range`, ordered
/// by `(index, twin)`; each branch's points ascend in `omega`, and where its
/// component folds in `omega` one frequency holds several points (ascending
/// in `delta`).
pub fn helical_branches(sw: &Swimmer, omega_range: (f64, f64), n: usize) -> Result<Vec<Branch>, BranchError> {
    let mut branches: Vec<Branch> = Vec::new();
    for w in omega_grid(omega_range, n)? {
        for (kind, p) in helical_at(sw, w)? {
            match branches.iter_mut().find(|b| b.kind == kind) {
                Some(b) => b.points.push(p),
                None => branches.push(Branch { kind, params: *sw.params(), variant: sw.variant(), points: vec![p] }),
            }
        }
    }
    branches.sort_by_key(|b| match b.kind {
        BranchKind::Helical { index, twin } => (index, twin == Twin::Minus),
        BranchKind::Tumbling { .. } => (0, false),
    });
    Ok(branches)
}

/// The helical branch `{index twin}` for `h = 0` sampled at `n` joint angles
/// spread over its component (closed forms only, no root finding), ascending in `omega`.
pub fn helical_branch_by_delta(sw: &Swimmer, index: usize, twin: Twin, n: usize) -> Result<Branch, BranchError> {
    let comps = helical_components(sw)?;
    let comp = comps
        .iter()
        .find(|c| c.index == index)
        .ok_or(BranchError::NotAvailable { reason: "no helical component with this index" })?;
    if n > super::solve::MAX_GRID {
        return Err(BranchError::InvalidInput { name: "n", value: n as f64, reason: "at most MAX_GRID = 1e6 samples" });
    }
    let n = n.max(2);
    let mut points = Vec::new();
    for i in 0..n {
        // stay strictly inside: the junction itself is theta = pi
        let d = comp.delta_lo + (comp.delta_hi - comp.delta_lo) * (i as f64 + 0.5) / n as f64;
        check_delta(d)?;
        if let Ok(p) = helical_point_at_delta(sw, d, twin) {
            points.push(p);
        }
    }
    points.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    Ok(Branch { kind: BranchKind::Helical { index, twin }, params: *sw.params(), variant: sw.variant(), points })
}

/// The coefficients at `delta` (re-exported convenience for users of branches).
pub fn coefficients_at(sw: &Swimmer, delta: f64) -> Result<Coefficients<f64>, BranchError> {
    check_delta(delta)?;
    Coefficients::new(sw, delta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PhysicalParams;

    #[test]
    fn in_units_matches_units() {
        let phys = PhysicalParams::paper_nominal();
        let units = phys.units().unwrap();
        let sw = Swimmer::first_principles(phys.to_params(4.0).unwrap()).unwrap();
        let omega = units.omega(4.0);
        let pts = helical_at(&sw, omega).unwrap();
        assert!(!pts.is_empty());
        for (_, p) in pts {
            let q = p.in_units(&units);
            assert_eq!(q, PhysicalPoint { f_hz: units.hz(p.omega), vz_um_s: units.um_per_s(p.vz), pitch_um: units.um(p.pitch) });
            assert!((q.f_hz - 4.0).abs() < 1e-12);
            // pitch per cycle = V_z / f
            assert!((q.pitch_um - q.vz_um_s / q.f_hz).abs() < 1e-9 * q.vz_um_s.abs().max(1.0), "{q:?}");
            assert!(q.vz_um_s != 0.0);
        }
    }
}
