//! The bifurcation diagram in `omega` for **any** axial field `h` (conic
//! field), any `eta`, drag and variant, started from the closed-form helical
//! solutions instead of from planar tumbling.
//!
//! 1. At `omega_start` every root of the scalar equation
//!    ([`crate::branches::helical_at`]: all roots `delta`, both twins) gives
//!    a closed-form state `euler_zxz(beta, theta, psi)`, `delta`; Newton at
//!    fixed `omega` ([`start_from_guess`]) puts it on the model's `g = 0`.
//! 2. From each root not already lying on a computed curve, the curve is
//!    continued up (to `omega_max`) and down (to `omega_min`, or until it
//!    ends at a chart/domain bound or an error), and the two halves are joined
//!    into one curve. A root is on a computed curve if the curve crosses
//!    `omega_start` at a state whose nearest root is that one.
//! 3. Each curve is cut where the mirror twin `s_psi` (sign of
//!    `(sin psi, cos psi) . (-r_xy, r_xx)`) changes: for `h = 0` the two
//!    twins are one smooth curve through the pitchfork with tumbling at
//!    `theta = pi`, `omega_0`; for `h != 0` the twin is constant on a curve.
//!    Each piece is a [`ConicFamily`], ordered so that its first point has
//!    the smaller `omega`.
//! 4. Each family gets its sense of swimming (sign of its mean `V_z`), its
//!    stability changes ([`StabilityChange`], oriented along the family) and,
//!    if it is stable somewhere, its step-out ([`first_loss_of_stability`]
//!    on the family in that order).

use super::branch::{continue_branch, start_from_guess, SwimmerBifurcation, SwimmerBranch, SwimmerPoint};
use super::diagram::{first_loss_of_stability, StepOut};
use super::error::AnalysisError;
use crate::branches::coefficients::Coefficients;
use crate::branches::{find_root, helical_at, scalar_equation, BranchKind, BranchPoint, ConicTrial, RootTolerance, Twin};
use crate::continuation::{BifurcationKind, ContinuationSettings, HopfInfo, StartPoint, StopReason};
use crate::model::chart::euler_zxz;
use crate::model::Swimmer;
use nalgebra::Matrix3;

/// Settings of [`conic_diagram`].
#[derive(Debug, Clone, PartialEq)]
pub struct ConicSettings {
    /// Frequency at which the closed-form roots are taken (`> 0`).
    pub omega_start: f64,
    /// Lower bound of the continuation (`0 < omega_min < omega_start`).
    pub omega_min: f64,
    /// Upper bound (`> omega_start`).
    pub omega_max: f64,
    /// Engine settings (`p_min`, `p_max`, `direction` are set from the fields above).
    pub continuation: ContinuationSettings,
}

impl Default for ConicSettings {
    fn default() -> Self {
        let (omega_min, omega_max) = (0.05, 20.0);
        let continuation = ContinuationSettings { ds: 0.01, ds_max: 0.25, max_steps: 4000, ..ContinuationSettings::within(omega_min, omega_max) };
        ConicSettings { omega_start: 2.0, omega_min, omega_max, continuation }
    }
}

impl ConicSettings {
    fn validate(&self) -> Result<ContinuationSettings, AnalysisError> {
        if !(self.omega_start.is_finite() && self.omega_start > 0.0) {
            return Err(AnalysisError::InvalidSettings { field: "omega_start", reason: "must be finite and > 0" });
        }
        if !(self.omega_min.is_finite() && self.omega_min > 0.0 && self.omega_min < self.omega_start) {
            return Err(AnalysisError::InvalidSettings { field: "omega_min", reason: "must be finite, > 0 and < omega_start" });
        }
        if !(self.omega_max.is_finite() && self.omega_max > self.omega_start) {
            return Err(AnalysisError::InvalidSettings { field: "omega_max", reason: "must be finite and > omega_start" });
        }
        let mut c = self.continuation.clone();
        c.p_min = self.omega_min;
        c.p_max = self.omega_max;
        c.validate()?;
        Ok(c)
    }
}

/// A change of the number of unstable eigenvalues on a family (or a fold /
/// branch point without one), oriented along the family.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityChange {
    /// Fold, branch point or Hopf.
    pub kind: BifurcationKind,
    /// Where.
    pub omega: f64,
    /// Joint angle there.
    pub delta: f64,
    /// Unstable eigenvalues before / after, along the family's order.
    pub unstable_before: Option<usize>,
    /// See `unstable_before`.
    pub unstable_after: Option<usize>,
    /// Hopf frequency and first Lyapunov coefficient.
    pub hopf: Option<HopfInfo>,
}

/// A closed-form root at `omega_start` and the family it lies on.
#[derive(Debug, Clone)]
pub struct ConicRoot {
    /// `{index twin}` as numbered by [`crate::branches::helical_at`].
    pub kind: BranchKind,
    /// The closed-form point.
    pub point: BranchPoint,
    /// Index into [`ConicDiagram::families`] (`None` if the start failed or no family contains it).
    pub family: Option<usize>,
    /// Why the start failed, if it did.
    pub error: Option<AnalysisError>,
}

/// One family: a continued curve of helical solutions with one mirror twin.
#[derive(Debug, Clone)]
pub struct ConicFamily {
    /// Its mirror twin `s_psi`.
    pub twin: Twin,
    /// `+1` if it swims towards `+z` (mean `V_z > 0`), `-1` otherwise.
    pub sense: i8,
    /// Contains a linearly stable point.
    pub stable_somewhere: bool,
    /// User-facing, e.g. `"+ (V_z>0) stable-part"`: the sign is the swimming
    /// direction (`+` towards `+z`, as [`Self::sense`]), never the internal `s_psi`.
    pub label: String,
    /// The points (first has the smaller `omega`) and bifurcations (oriented the same way).
    pub branch: SwimmerBranch,
    /// Stop reasons of the two continuation halves of the curve it was cut from (down, up).
    pub stops: (StopReason, StopReason),
    /// Every located bifurcation, in order.
    pub changes: Vec<StabilityChange>,
    /// First loss of stability along the family (only if `stable_somewhere`).
    pub step_out: Option<StepOut>,
    /// `omega` where the family meets tumbling at `theta = pi` (`h = 0`): its located fold there, else its branch point.
    pub junction: Option<f64>,
}

impl ConicFamily {
    /// `(min omega, max omega)` of the points.
    pub fn omega_range(&self) -> (f64, f64) {
        let it = self.branch.points.iter().map(|p| p.omega);
        (it.clone().fold(f64::INFINITY, f64::min), it.fold(f64::NEG_INFINITY, f64::max))
    }

    /// The family's point nearest to `omega` (by `|omega_i - omega|`), linear
    /// interpolation of `delta` between the two points bracketing it (first bracket).
    pub fn delta_at(&self, omega: f64) -> Option<f64> {
        self.branch.points.windows(2).find_map(|w| {
            let (a, b) = (&w[0], &w[1]);
            if (a.omega - omega) * (b.omega - omega) <= 0.0 && a.omega != b.omega {
                let t = (omega - a.omega) / (b.omega - a.omega);
                Some(a.delta + t * (b.delta - a.delta))
            } else {
                None
            }
        })
    }
}

/// The diagram for any `h`.
#[derive(Debug, Clone)]
pub struct ConicDiagram {
    /// `omega_start` used.
    pub omega_start: f64,
    /// The closed-form roots at `omega_start`.
    pub roots: Vec<ConicRoot>,
    /// The families.
    pub families: Vec<ConicFamily>,
}

impl ConicDiagram {
    /// Families that are stable somewhere.
    pub fn stable_families(&self) -> impl Iterator<Item = &ConicFamily> {
        self.families.iter().filter(|f| f.stable_somewhere)
    }
}

/// The mirror twin of a continued point: sign of `(sin psi, cos psi) . (-r_xy, r_xx)`;
/// `None` at the gimbal lock (`theta = 0, pi`) or where the sign is not defined.
pub fn point_twin(sw: &Swimmer, p: &SwimmerPoint) -> Option<Twin> {
    if p.euler.gimbal_locked {
        return None;
    }
    let c = Coefficients::<f64>::new(sw, p.delta).ok()?;
    let (sp, cp) = p.euler.psi.sin_cos();
    let s = -c.r_xy * sp + c.r_xx * cp;
    if !(s.abs() > 1e-12 * (c.r_xx.hypot(c.r_xy))) {
        return None;
    }
    Some(if s > 0.0 { Twin::Plus } else { Twin::Minus })
}

/// The conic closed form at joint angle `delta` for `twin`: the root `omega`
/// of the scalar equation `E(delta, omega) = 0` nearest `omega_guess`
/// (bracket grown geometrically around the guess), and the orientation
/// `euler_zxz(beta, theta, psi)` there.
pub fn conic_closed_form_at(sw: &Swimmer, delta: f64, omega_guess: f64, twin: Twin) -> Result<(f64, Matrix3<f64>), AnalysisError> {
    let f = |w: f64| scalar_equation(sw, delta, w, twin);
    let mut eps = 1e-9;
    let mut bracket = None;
    while eps < 0.5 {
        let (a, b) = (omega_guess * (1.0 - eps), omega_guess * (1.0 + eps));
        let (fa, fm, fb) = (f(a), f(omega_guess), f(b));
        if fm == 0.0 {
            bracket = Some((omega_guess, omega_guess));
            break;
        }
        if fa * fm <= 0.0 {
            bracket = Some((a, omega_guess));
            break;
        }
        if fm * fb <= 0.0 {
            bracket = Some((omega_guess, b));
            break;
        }
        eps *= 4.0;
    }
    let (a, b) = bracket.ok_or(AnalysisError::InvalidSettings { field: "omega_guess", reason: "no sign change of the scalar equation near the guess" })?;
    let w = if a == b { a } else { find_root(f, a, b, RootTolerance::default())? };
    let t = ConicTrial::<f64>::new(sw, delta, w, twin)?;
    let s = t.state(delta);
    Ok((w, euler_zxz(s[0], s[1], s[2])))
}

fn dist(a: (f64, f64, &Matrix3<f64>), b: (f64, f64, &Matrix3<f64>)) -> f64 {
    ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2) + (a.2 - b.2).norm_squared()).sqrt()
}

fn key(p: &SwimmerPoint) -> (f64, f64, &Matrix3<f64>) {
    (p.omega, p.delta, &p.rotation)
}

/// Index `i` of the segment `(points[i], points[i+1])` the bifurcation lies on.
fn segment_of(points: &[SwimmerPoint], b: &SwimmerPoint) -> usize {
    let mut best = (f64::INFINITY, 0);
    for (i, w) in points.windows(2).enumerate() {
        let e = dist(key(&w[0]), key(b)) + dist(key(b), key(&w[1])) - dist(key(&w[0]), key(&w[1]));
        if e < best.0 {
            best = (e, i);
        }
    }
    best.1
}

fn reversed_bif(mut b: SwimmerBifurcation) -> SwimmerBifurcation {
    std::mem::swap(&mut b.unstable_before, &mut b.unstable_after);
    b.point.n_unstable = b.unstable_after.unwrap_or(b.point.n_unstable);
    b
}

/// Bifurcations with their segment index.
type Placed = Vec<(usize, SwimmerBifurcation)>;

/// A joined curve: points in order and bifurcations placed on segments.
struct Curve {
    points: Vec<SwimmerPoint>,
    /// With the points past the bounds (for recognising roots on the curve).
    all: Vec<SwimmerPoint>,
    bifs: Placed,
    stops: (StopReason, StopReason),
    charts: usize,
}

fn join(down: SwimmerBranch, up: SwimmerBranch, lo: f64, hi: f64) -> Curve {
    let inside = |p: &SwimmerPoint| p.omega >= lo && p.omega <= hi;
    let mut all: Vec<SwimmerPoint> = down.points.iter().rev().cloned().collect();
    all.extend(up.points.iter().skip(1).cloned());
    // the engine keeps the first point past a bound: drop it (the ends only) from the points
    let mut points: Vec<SwimmerPoint> = all.iter().skip_while(|p| !inside(p)).cloned().collect();
    while points.last().is_some_and(|p| !inside(p)) {
        points.pop();
    }
    let mut bifs = Vec::new();
    for b in down.bifurcations.into_iter().rev().map(reversed_bif).chain(up.bifurcations) {
        if inside(&b.point) && points.len() > 1 {
            bifs.push((segment_of(&points, &b.point), b));
        }
    }
    Curve { points, all, bifs, stops: (down.stop, up.stop), charts: down.charts + up.charts }
}

/// `g` already contains `f`: same twin, and (nearly) every point of `f` is
/// within a small state distance of a point of `g` or of one of its segments.
fn covers(g: &ConicFamily, f: &ConicFamily) -> bool {
    if g.twin != f.twin || f.branch.points.is_empty() {
        return false;
    }
    let near = |p: &SwimmerPoint| {
        g.branch.points.windows(2).any(|w| {
            let seg = super::branch::state_distance(&w[0], &w[1]);
            super::branch::state_distance(&w[0], p) + super::branch::state_distance(p, &w[1]) - seg < 1e-3 * (1.0 + seg)
        })
    };
    let inside = f.branch.points.iter().filter(|p| near(p)).count();
    inside as f64 >= 0.9 * f.branch.points.len() as f64
}

/// Does the curve cross `omega` at a state whose nearest root (among `roots`) is `j`?
fn passes_through(points: &[SwimmerPoint], omega: f64, roots: &[(Matrix3<f64>, f64)], j: usize) -> bool {
    points.windows(2).any(|w| {
        let (a, b) = (&w[0], &w[1]);
        if !((a.omega - omega) * (b.omega - omega) <= 0.0 && a.omega != b.omega) {
            return false;
        }
        let t = (omega - a.omega) / (b.omega - a.omega);
        let d = a.delta + t * (b.delta - a.delta);
        let r = a.rotation + (b.rotation - a.rotation) * t;
        let k = (omega, d, &r);
        let dj = dist(k, (omega, roots[j].1, &roots[j].0));
        let nearest = roots.iter().all(|(q, dd)| dist(k, (omega, *dd, q)) >= dj);
        nearest && dj < 0.1
    })
}

fn cut_into_families(sw: &Swimmer, curve: Curve) -> Vec<ConicFamily> {
    let n = curve.points.len();
    let twins: Vec<Option<Twin>> = curve.points.iter().map(|p| point_twin(sw, p)).collect();
    // fill undefined twins from the nearest defined neighbour before them (or after)
    let mut filled = twins.clone();
    let mut last = twins.iter().flatten().next().copied().unwrap_or(Twin::Plus);
    for t in filled.iter_mut() {
        match t {
            Some(x) => last = *x,
            None => *t = Some(last),
        }
    }
    // pieces [start, end] (inclusive point indices) of constant twin
    let mut pieces = Vec::new();
    let mut s = 0;
    for i in 1..=n {
        if i == n || filled[i] != filled[i - 1] {
            pieces.push((s, i - 1, filled[s].unwrap_or(Twin::Plus)));
            s = i;
        }
    }
    let mut out = Vec::new();
    for (a, b, twin) in pieces {
        if b == a {
            continue; // a single point between two cuts (the crossing itself)
        }
        let mut points: Vec<SwimmerPoint> = curve.points[a..=b].to_vec();
        // bifurcations on segments inside the piece, plus those on the cut segments either side
        let lo = a.saturating_sub(1);
        let mut bifs: Vec<SwimmerBifurcation> =
            curve.bifs.iter().filter(|(k, _)| *k >= lo && (*k < b || (*k == b && b + 1 < n))).map(|(_, x)| x.clone()).collect();
        if points.len() > 1 && points[0].omega > points[points.len() - 1].omega {
            points.reverse();
            bifs = bifs.into_iter().rev().map(reversed_bif).collect();
        }
        let stop = curve.stops.1.clone();
        let branch = SwimmerBranch { points, bifurcations: bifs, warnings: Vec::new(), stop, charts: curve.charts, closed: false };
        out.push(family(branch, twin, curve.stops.clone()));
    }
    out
}

fn family(branch: SwimmerBranch, twin: Twin, stops: (StopReason, StopReason)) -> ConicFamily {
    let vz: f64 = branch.points.iter().map(|p| p.vz).sum();
    let sense = if vz >= 0.0 { 1 } else { -1 };
    let stable_somewhere = branch.points.iter().any(|p| p.stable());
    let changes = branch
        .bifurcations
        .iter()
        .map(|b| StabilityChange {
            kind: b.kind,
            omega: b.point.omega,
            delta: b.point.delta,
            unstable_before: b.unstable_before,
            unstable_after: b.unstable_after,
            hopf: b.hopf,
        })
        .collect();
    let step_out = stable_somewhere.then(|| first_loss_of_stability(&branch));
    // Along a bent branch the pitchfork is also a turning point in omega
    // (omega - omega_0 ~ s^2): the fold is located there precisely, while the
    // determinant test of the coinciding branch point is degenerate. Prefer it.
    // (there the fold is degenerate: its state is determined only to ~1e-6
    // along the crossing direction, its omega to round-off, so it counts by
    // its accuracy in omega)
    let at_lock = |b: &&SwimmerBifurcation| {
        let sharp = b.raw.located || (b.kind == BifurcationKind::Fold && b.raw.accuracy.p <= 1e-9 * (1.0 + b.raw.p.abs()));
        sharp && (b.point.euler.theta - std::f64::consts::PI).abs() < 1e-4
    };
    let junction = branch
        .bifurcations
        .iter()
        .filter(at_lock)
        .find(|b| b.kind == BifurcationKind::Fold)
        .or_else(|| branch.bifurcations.iter().filter(at_lock).find(|b| b.kind == BifurcationKind::BranchPoint))
        .map(|b| b.point.omega);
    let label = family_label(sense, stable_somewhere);
    ConicFamily { twin, sense, stable_somewhere, label, branch, stops, changes, step_out, junction }
}

/// The user-visible label of a family swimming towards `sign(sense) z`:
/// `+` if `V_z > 0`, `-` otherwise (the internal twin `s_psi` is not shown).
fn family_label(sense: i8, stable_somewhere: bool) -> String {
    format!(
        "{} (V_z{}0){}",
        if sense > 0 { "+" } else { "-" },
        if sense > 0 { ">" } else { "<" },
        if stable_somewhere { " stable-part" } else { " unstable" }
    )
}

/// The diagram for any `h`: all helical families through the closed-form
/// roots at `omega_start`, continued to `[omega_min, omega_max]` (see the
/// module documentation).
pub fn conic_diagram(sw: &Swimmer, settings: &ConicSettings) -> Result<ConicDiagram, AnalysisError> {
    let cs = settings.validate()?;
    let w0 = settings.omega_start;
    let (lo, hi) = (settings.omega_min, settings.omega_max);
    // seeds: omega_start first, then a log grid (catches families that do not cross omega_start)
    let mut seeds = vec![w0];
    let (a, b) = ((lo * 1.05).ln(), (hi * 0.95).ln());
    seeds.extend((0..SEED_SCAN).map(|i| (a + (b - a) * (i as f64 + 0.5) / SEED_SCAN as f64).exp()));
    let mut roots: Vec<ConicRoot> = Vec::new();
    let mut curves: Vec<Curve> = Vec::new();
    for &w in &seeds {
        let found = helical_at(sw, w)?;
        let keys: Vec<(Matrix3<f64>, f64)> = found.iter().map(|(_, p)| (euler_zxz(p.qa[0], p.qa[1], p.qa[2]), p.delta)).collect();
        for (j, (kind, point)) in found.into_iter().enumerate() {
            let mut root = ConicRoot { kind, point, family: None, error: None };
            let known = curves.iter().any(|c| passes_through(&c.all, w, &keys, j));
            if !known {
                match continue_root(sw, &keys[j], w, &cs) {
                    Ok(c) => curves.push(c),
                    Err(e) => root.error = Some(e),
                }
            }
            if w == w0 || !known {
                roots.push(root);
            }
        }
    }
    let mut families: Vec<ConicFamily> = Vec::new();
    for c in curves {
        for f in cut_into_families(sw, c) {
            // the same family reached from two seeds: keep the first
            if !families.iter().any(|g| covers(g, &f)) {
                families.push(f);
            }
        }
    }
    for r in roots.iter_mut() {
        let key = [(euler_zxz(r.point.qa[0], r.point.qa[1], r.point.qa[2]), r.point.delta)];
        let tw = twin_of(&r.kind);
        r.family = families.iter().position(|f| f.twin == tw && passes_through(&f.branch.points, r.point.omega, &key, 0));
    }
    Ok(ConicDiagram { omega_start: w0, roots, families })
}

/// Number of extra log-spaced seed frequencies in `[omega_min, omega_max]`.
pub const SEED_SCAN: usize = 16;

fn continue_root(sw: &Swimmer, key: &(Matrix3<f64>, f64), w: f64, cs: &ContinuationSettings) -> Result<Curve, AnalysisError> {
    let (chart, start) = start_from_guess(sw, &key.0, key.1, w, cs)?;
    let flipped = StartPoint { tangent_x: -start.tangent_x, tangent_p: -start.tangent_p, ..start.clone() };
    let (up_start, down_start) = if start.tangent_p >= 0.0 { (start, flipped) } else { (flipped, start) };
    let up = continue_branch(sw, chart, up_start, cs)?;
    let down = continue_branch(sw, chart, down_start, cs)?;
    Ok(join(down, up, cs.p_min, cs.p_max))
}

fn twin_of(k: &BranchKind) -> Twin {
    match k {
        BranchKind::Helical { twin, .. } => *twin,
        BranchKind::Tumbling { .. } => Twin::Plus,
    }
}
