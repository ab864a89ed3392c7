//! The two-parameter driver: pseudo-arclength continuation of a
//! [`CurveSystem`] in `p2`, as an iterator over curve points, with the
//! codimension-two points and the requested values located along the way.

use super::super::derivatives::{linearize, second_derivative};
use super::super::detection::illinois;
use super::super::engine::{Continuation, StartPoint};
use super::super::error::{ContinuationError, Result};
use super::super::hopf::first_lyapunov_coefficient;
use super::super::linalg::Weights;
use super::super::newton::correct_arclength;
use super::super::point::{Bifurcation, BifurcationKind, Point, StopReason};
use super::super::problem::{DimAllocator, StateDim};
use super::super::settings::{ContinuationSettings, Detection, Direction};
use super::super::stability::{im_floor, is_complex};
use super::problem2::{Freeze, Problem2};
use super::systems::{CurveKind, CurveSystem};
use nalgebra::{Complex, DVector, DefaultAllocator, Dyn, OVector};

/// Settings of a two-parameter run: one plain struct with `Default` and
/// [`CurveSettings::validate`], as [`ContinuationSettings`].
#[derive(Clone, Debug, PartialEq)]
pub struct CurveSettings {
    /// The pseudo-arclength settings of the augmented system; `p_min`,
    /// `p_max` bound `p2`, `direction` is the initial sense in `p2`. Its own
    /// `detect` flags are ignored (the driver monitors the codimension-two
    /// test functions instead).
    pub continuation: ContinuationSettings,
    /// Lower bound on `p1`: the run stops after the first point below it.
    pub p1_min: f64,
    /// Upper bound on `p1`.
    pub p1_max: f64,
    /// Monitor and locate the codimension-two points of the curve kind.
    pub detect_codim2: bool,
    /// First Lyapunov coefficient at every point of a Hopf curve (needed for
    /// generalised Hopf points).
    pub lyapunov: bool,
    /// Values of `p2` at which a point is placed exactly (AUTO's UZ).
    pub at_p2: Vec<f64>,
    /// Values of `p1` at which a point is placed exactly.
    pub at_p1: Vec<f64>,
    /// Stop a Hopf curve at a Bogdanov–Takens point (`ω → 0`), where it ends.
    pub stop_at_bogdanov_takens: bool,
    /// Locate the turning points of the curve in `p2` (`dp2/ds = 0`): folds
    /// of the augmented system in its continuation parameter, detected by
    /// the sign of the tangent's `p2` component and located by the engine's
    /// Newton on the minimally augmented fold system of [`CurveSystem`]
    /// (exact, independent of the steps); reported in [`CurveStep::turns`].
    pub locate_turns: bool,
}

impl Default for CurveSettings {
    fn default() -> Self {
        CurveSettings {
            continuation: ContinuationSettings {
                detect: Detection { stability: false, fold: false, branch_point: false, hopf: false },
                ..Default::default()
            },
            p1_min: f64::NEG_INFINITY,
            p1_max: f64::INFINITY,
            detect_codim2: true,
            lyapunov: true,
            at_p2: Vec::new(),
            at_p1: Vec::new(),
            stop_at_bogdanov_takens: true,
            locate_turns: false,
        }
    }
}

impl CurveSettings {
    /// Check every field ([`ContinuationSettings::validate`], `p1_min < p1_max`,
    /// finite requested values).
    pub fn validate(&self) -> Result<()> {
        self.continuation.validate()?;
        if self.p1_min.is_nan() || self.p1_max.is_nan() || self.p1_min >= self.p1_max {
            return Err(ContinuationError::InvalidSettings { field: "p1_min/p1_max", reason: "must satisfy p1_min < p1_max".into() });
        }
        if self.at_p1.iter().chain(self.at_p2.iter()).any(|v| !v.is_finite()) {
            return Err(ContinuationError::InvalidSettings { field: "at_p1/at_p2", reason: "requested values must be finite".into() });
        }
        Ok(())
    }
}

/// Kind of a codimension-two point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Codim2Kind {
    /// Cusp (on a fold curve): the quadratic coefficient `⟨w, B(v, v)⟩` vanishes.
    Cusp,
    /// Bogdanov–Takens: a double zero eigenvalue; on a fold curve `⟨w, v⟩ = 0`,
    /// on a Hopf curve `ω → 0`.
    BogdanovTakens,
    /// Fold-Hopf (zero-Hopf): a zero eigenvalue and a pair `±iω`.
    FoldHopf,
    /// Generalised Hopf (Bautin): `l1 = 0` on a Hopf curve.
    GeneralizedHopf,
    /// Double Hopf: two pairs on the imaginary axis.
    DoubleHopf,
}

impl Codim2Kind {
    /// `"cusp"`, `"bogdanov-takens"`, `"fold-hopf"`, `"generalized-hopf"`, `"double-hopf"`.
    pub fn name(self) -> &'static str {
        match self {
            Codim2Kind::Cusp => "cusp",
            Codim2Kind::BogdanovTakens => "bogdanov-takens",
            Codim2Kind::FoldHopf => "fold-hopf",
            Codim2Kind::GeneralizedHopf => "generalized-hopf",
            Codim2Kind::DoubleHopf => "double-hopf",
        }
    }
}

/// Values of the codimension-two test functions at a curve point (`None`
/// where a test does not apply or is undefined there).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TestValues {
    /// Fold curves: `⟨w, B(v, v)⟩` (`v`, `w` unit right/left null vectors).
    pub cusp: Option<f64>,
    /// Fold curves: `⟨w, v⟩`; Hopf curves: `ω`.
    pub bogdanov_takens: Option<f64>,
    /// Fold curves: product of `Re λ` over the complex pairs `Im λ > 0`;
    /// Hopf curves: product of the real eigenvalues other than the critical pair.
    pub fold_hopf: Option<f64>,
    /// Hopf curves: `l1`.
    pub generalized_hopf: Option<f64>,
    /// Hopf curves: product of `Re λ` over the other complex pairs `Im λ > 0`.
    pub double_hopf: Option<f64>,
}

impl TestValues {
    fn get(&self, k: Codim2Kind) -> Option<f64> {
        match k {
            Codim2Kind::Cusp => self.cusp,
            Codim2Kind::BogdanovTakens => self.bogdanov_takens,
            Codim2Kind::FoldHopf => self.fold_hopf,
            Codim2Kind::GeneralizedHopf => self.generalized_hopf,
            Codim2Kind::DoubleHopf => self.double_hopf,
        }
    }
}

/// One point of a curve of codimension-one points.
#[derive(Clone, Debug)]
pub struct CurvePoint<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// State `x` (all coordinates; on a symmetric branch-point curve the
    /// symmetry-breaking ones are zero).
    pub x: OVector<f64, N>,
    /// First parameter.
    pub p1: f64,
    /// Second parameter.
    pub p2: f64,
    /// Hopf curves: the frequency `ω` of the critical pair `±iω`.
    pub omega: Option<f64>,
    /// Hopf curves (with [`CurveSettings::lyapunov`]): the first Lyapunov coefficient.
    pub l1: Option<f64>,
    /// Eigenvalues of `f_x`.
    pub eigenvalues: OVector<Complex<f64>, N>,
    /// The codimension-two test functions.
    pub tests: TestValues,
    /// Arclength of the augmented system from the start.
    pub arclength: f64,
    /// Index of the point (`0`: start; located points carry the index of the step after which they lie).
    pub step: usize,
}

/// A located codimension-two point.
#[derive(Clone, Debug)]
pub struct Codim2Point<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// What it is.
    pub kind: Codim2Kind,
    /// The point on the curve.
    pub point: CurvePoint<N>,
    /// The test function there (≈ 0).
    pub test_value: f64,
    /// The zero was bracketed to `location_tol` in arclength.
    pub located: bool,
}

/// Why a curve ended.
#[derive(Clone, Debug, PartialEq)]
pub enum CurveStop {
    /// `max_steps` points.
    MaxSteps,
    /// `p2` left `[p_min, p_max]`.
    P2Bound,
    /// `p1` left `[p1_min, p1_max]`.
    P1Bound,
    /// A Hopf curve reached a Bogdanov–Takens point.
    BogdanovTakens,
    /// An error (domain, collapsed step, ...).
    Error(ContinuationError),
}

/// What one step of the iterator gives: the new point and what was located
/// between the previous point and it.
#[derive(Clone, Debug)]
pub struct CurveStep<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// The accepted point.
    pub point: CurvePoint<N>,
    /// Codimension-two points located on the last segment.
    pub special: Vec<Codim2Point<N>>,
    /// Points exactly at requested values on the last segment.
    pub at: Vec<CurvePoint<N>>,
    /// Turning points in `p2` located on the last segment
    /// ([`CurveSettings::locate_turns`]).
    pub turns: Vec<CurvePoint<N>>,
}

/// A computed curve.
#[derive(Clone, Debug)]
pub struct Curve<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// Fold, Hopf or symmetric branch point.
    pub kind: CurveKind,
    /// All points, start first.
    pub points: Vec<CurvePoint<N>>,
    /// Located codimension-two points, in order along the curve.
    pub special: Vec<Codim2Point<N>>,
    /// Points at the requested values, in order along the curve.
    pub at: Vec<CurvePoint<N>>,
    /// Located turning points in `p2` ([`CurveSettings::locate_turns`]), in order along the curve.
    pub turns: Vec<CurvePoint<N>>,
    /// Why it ended.
    pub stop: CurveStop,
}

/// A start for a curve: a codimension-one point of the one-parameter problem
/// (e.g. located by [`crate::continuation::continuation`] on [`Freeze::first`]).
#[derive(Clone, Debug)]
pub struct CurveStart<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// State.
    pub x: OVector<f64, N>,
    /// First parameter.
    pub p1: f64,
    /// Second parameter.
    pub p2: f64,
    /// Hopf frequency (Hopf curves only; ignored otherwise).
    pub omega: f64,
}

impl<N: StateDim> CurveStart<N>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// From a bifurcation of a one-parameter run in `p1` at `p2` (the Hopf
    /// frequency is taken from its [`crate::continuation::HopfInfo`]).
    pub fn from_bifurcation(b: &Bifurcation<N>, p2: f64) -> Self {
        let omega = b.hopf.map(|h| h.omega).unwrap_or(0.0);
        CurveStart { x: b.x.clone(), p1: b.p, p2, omega }
    }
}

/// Pseudo-arclength continuation of a curve of codimension-one points in two
/// parameters, one [`CurveStep`] per [`Iterator::next`].
///
/// The augmented system ([`CurveSystem`]) is continued by the one-parameter
/// engine ([`Continuation`]) in `p2`; after each accepted point the borders
/// are refreshed, the eigenvalues of `f_x` and the test functions
/// ([`TestValues`]) evaluated, and each sign change — of a test function, or
/// of `p2 − v` / `p1 − v` for a requested value `v` — located by Illinois
/// on corrected points between the two ends (the engine's locator). The
/// eigenvalue-based tests (fold-Hopf, double Hopf) are kept only where the
/// located value is a true zero, not a jump (a pair turning real).
pub struct CurveContinuation<'s, 'a, P: Problem2>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    sys: &'s CurveSystem<'a, P>,
    inner: Continuation<'s, CurveSystem<'a, P>>,
    settings: CurveSettings,
    prev: Option<(Point<Dyn>, CurvePoint<P::N>)>,
    stop: Option<CurveStop>,
    done: bool,
}

fn relative_zero(v: f64, a: f64, b: f64) -> bool {
    v.abs() <= 1e-6 * a.abs().max(b.abs())
}

impl<'s, 'a, P: Problem2> CurveContinuation<'s, 'a, P>
where
    DefaultAllocator: DimAllocator<P::N> + DimAllocator<Dyn>,
{
    /// Start at `start`: the borders are set to the null vectors there, the
    /// point is corrected onto the curve by Newton at fixed `p2`, and the
    /// first tangent points in `settings.continuation.direction` of `p2`.
    pub fn new(sys: &'s CurveSystem<'a, P>, start: &CurveStart<P::N>, settings: CurveSettings) -> Result<Self> {
        settings.validate()?;
        if sys.kind() == CurveKind::Hopf && !(start.omega.is_finite() && start.omega > 0.0) {
            return Err(ContinuationError::InvalidSettings { field: "omega", reason: "a Hopf curve starts at omega > 0".into() });
        }
        let z0 = sys.pack(&start.x, start.p1, start.omega);
        if z0.iter().any(|v| !v.is_finite()) || !start.p2.is_finite() {
            return Err(ContinuationError::NonFinite { context: "curve start" });
        }
        sys.init_borders(z0.as_slice(), start.p2);
        sys.refresh_borders(z0.as_slice(), start.p2);
        let mut cs = settings.continuation.clone();
        cs.detect = Detection { stability: false, fold: settings.locate_turns, branch_point: false, hopf: false };
        let inner = Continuation::new(sys, &z0, start.p2, cs)?;
        Ok(CurveContinuation { sys, inner, settings, prev: None, stop: None, done: false })
    }

    /// Start from a point already on the curve with a direction (no correction).
    pub fn from_start(sys: &'s CurveSystem<'a, P>, start: &StartPoint<Dyn>, settings: CurveSettings) -> Result<Self> {
        settings.validate()?;
        sys.refresh_borders(start.x.as_slice(), start.p);
        let mut cs = settings.continuation.clone();
        cs.detect = Detection { stability: false, fold: settings.locate_turns, branch_point: false, hopf: false };
        let inner = Continuation::from_start(sys, start, cs)?;
        Ok(CurveContinuation { sys, inner, settings, prev: None, stop: None, done: false })
    }

    /// Why the run stopped (`None` while running).
    pub fn stop_reason(&self) -> Option<&CurveStop> {
        self.stop.as_ref()
    }

    /// The curve point (eigenvalues, test functions) at an augmented point `z`.
    fn evaluate(&self, z: &DVector<f64>, p2: f64, arclength: f64, step: usize) -> Result<CurvePoint<P::N>> {
        let sys = self.sys;
        let problem = sys.problem();
        let (x, p1, omega) = sys.unpack(z.as_slice());
        let frozen = Freeze::first(problem, p2);
        let lin = linearize(&frozen, &x, p1);
        if !lin.is_finite() {
            return Err(ContinuationError::NonFinite { context: "Jacobian on the curve" });
        }
        let ev = <P::N as StateDim>::eigenvalues(&lin.fx)?;
        let mut tests = TestValues::default();
        let mut l1 = None;
        let om = if sys.kind() == CurveKind::Hopf { Some(omega) } else { None };
        if self.settings.detect_codim2 || self.settings.lyapunov {
            match sys.kind() {
                CurveKind::Fold => {
                    if let Some(nd) = sys.null_data(z.as_slice(), p2) {
                        let v = OVector::<f64, P::N>::from_iterator_generic(problem.dim(), nalgebra::U1, nd.vr.iter().copied());
                        let bvv = second_derivative(&frozen, &x, p1, (&v, 0.0), (&v, 0.0));
                        tests.cusp = Some(nd.wr.iter().zip(bvv.iter()).map(|(a, b)| a * b).sum());
                        tests.bogdanov_takens = Some(nd.wr.iter().zip(nd.vr.iter()).map(|(a, b)| a * b).sum());
                    }
                    // the eigenvalue nearest 0 is the fold's; the complex pairs of the rest
                    let floor = im_floor(&ev);
                    let pairs: Vec<f64> = ev.iter().filter(|l| l.im > 0.0 && is_complex(l, floor)).map(|l| l.re).collect();
                    if !pairs.is_empty() {
                        tests.fold_hopf = Some(pairs.iter().product());
                    }
                }
                CurveKind::Hopf => {
                    tests.bogdanov_takens = Some(omega);
                    // drop the eigenvalue nearest +iω and the one nearest −iω
                    let floor = im_floor(&ev);
                    let mut rest: Vec<Complex<f64>> = ev.iter().copied().collect();
                    for target in [Complex::new(0.0, omega), Complex::new(0.0, -omega)] {
                        if let Some(k) = (0..rest.len()).min_by(|&a, &b| (rest[a] - target).norm().total_cmp(&(rest[b] - target).norm())) {
                            rest.remove(k);
                        }
                    }
                    let reals: Vec<f64> = rest.iter().filter(|l| !is_complex(l, floor)).map(|l| l.re).collect();
                    if !reals.is_empty() {
                        tests.fold_hopf = Some(reals.iter().product());
                    }
                    let pairs: Vec<f64> = rest.iter().filter(|l| l.im > 0.0 && is_complex(l, floor)).map(|l| l.re).collect();
                    if !pairs.is_empty() {
                        tests.double_hopf = Some(pairs.iter().product());
                    }
                    if self.settings.lyapunov && omega > 0.0 {
                        l1 = first_lyapunov_coefficient(&frozen, &x, p1, omega).ok();
                        tests.generalized_hopf = l1;
                    }
                }
                CurveKind::SymmetricBranchPoint => {}
            }
        }
        Ok(CurvePoint { x, p1, p2, omega: om, l1, eigenvalues: ev, tests, arclength, step })
    }

    /// Corrected point at fraction `sg ∈ (0, 1)` of the segment `a → b`
    /// (predictor on the chord, hyperplane normal to `a`'s tangent).
    fn sample(&self, a: &Point<Dyn>, b: &Point<Dyn>, sg: f64) -> Result<CurvePoint<P::N>> {
        let w: &Weights<Dyn> = self.inner.weights();
        let xp = &a.x * (1.0 - sg) + &b.x * sg;
        let pp = a.p * (1.0 - sg) + b.p * sg;
        let c = correct_arclength(self.sys, &xp, pp, &a.tangent_x, a.tangent_p, &self.settings.continuation, w)?;
        let s = a.arclength + sg * (b.arclength - a.arclength);
        self.evaluate(&c.x, c.p, s, a.step)
    }

    /// Locate a zero of `g` on the segment; `None` if not confirmed.
    fn locate<G: Fn(&CurvePoint<P::N>) -> Option<f64>>(&self, a: (&Point<Dyn>, &CurvePoint<P::N>), b: (&Point<Dyn>, &CurvePoint<P::N>), g: G) -> Option<(CurvePoint<P::N>, f64, bool)> {
        let ga = g(a.1)?;
        let gb = g(b.1)?;
        if !(ga * gb < 0.0) {
            return None;
        }
        let len = (b.0.arclength - a.0.arclength).abs().max(f64::MIN_POSITIVE);
        let tol = (self.settings.continuation.location_tol / len).min(1e-3);
        let f = |sg: f64, _: (f64, &CurvePoint<P::N>), _: (f64, &CurvePoint<P::N>)| {
            let pt = self.sample(a.0, b.0, sg)?;
            let v = g(&pt).ok_or(ContinuationError::NonFinite { context: "test function" })?;
            Ok((v, pt))
        };
        let loc = illinois(f, 0.0, ga, a.1.clone(), 1.0, gb, b.1.clone(), tol);
        Some((loc.data, loc.value, loc.located))
    }

    fn events(&mut self, a: &(Point<Dyn>, CurvePoint<P::N>), b: &(Point<Dyn>, CurvePoint<P::N>)) -> (Vec<Codim2Point<P::N>>, Vec<CurvePoint<P::N>>) {
        let mut special = Vec::new();
        let ends = ((&a.0, &a.1), (&b.0, &b.1));
        if self.settings.detect_codim2 {
            let kinds: &[Codim2Kind] = match self.sys.kind() {
                CurveKind::Fold => &[Codim2Kind::Cusp, Codim2Kind::BogdanovTakens, Codim2Kind::FoldHopf],
                CurveKind::Hopf => &[Codim2Kind::BogdanovTakens, Codim2Kind::GeneralizedHopf, Codim2Kind::FoldHopf, Codim2Kind::DoubleHopf],
                CurveKind::SymmetricBranchPoint => &[],
            };
            for &k in kinds {
                let (ga, gb) = (a.1.tests.get(k), b.1.tests.get(k));
                if let Some((pt, val, located)) = self.locate(ends.0, ends.1, |p| p.tests.get(k)) {
                    let eigen_based = matches!(k, Codim2Kind::FoldHopf | Codim2Kind::DoubleHopf);
                    let genuine = relative_zero(val, ga.unwrap_or(0.0), gb.unwrap_or(0.0));
                    if eigen_based && !(located && genuine) {
                        continue;
                    }
                    special.push(Codim2Point { kind: k, point: pt, test_value: val, located });
                }
            }
            special.sort_by(|x, y| x.point.arclength.total_cmp(&y.point.arclength));
        }
        let mut at = Vec::new();
        for &v in &self.settings.at_p2 {
            if let Some((pt, _, _)) = self.locate(ends.0, ends.1, |p| Some(p.p2 - v)) {
                at.push(pt);
            }
        }
        for &v in &self.settings.at_p1 {
            if let Some((pt, _, _)) = self.locate(ends.0, ends.1, |p| Some(p.p1 - v)) {
                at.push(pt);
            }
        }
        at.sort_by(|x, y| x.arclength.total_cmp(&y.arclength));
        (special, at)
    }

    /// The next step (same as [`Iterator::next`]).
    pub fn next_step(&mut self) -> Option<Result<CurveStep<P::N>>> {
        if self.done {
            return None;
        }
        if self.stop.is_some() {
            self.done = true;
            return None;
        }
        let pt = match self.inner.next_point() {
            None => {
                self.stop = Some(match self.inner.stop_reason() {
                    Some(StopReason::ParameterBound) => CurveStop::P2Bound,
                    Some(StopReason::Error(e)) => CurveStop::Error(e.clone()),
                    _ => CurveStop::MaxSteps,
                });
                self.done = true;
                return None;
            }
            Some(Err(e)) => {
                self.stop = Some(CurveStop::Error(e.clone()));
                self.done = true;
                return Some(Err(e));
            }
            Some(Ok(p)) => p,
        };
        let cp = match self.evaluate(&pt.x, pt.p, pt.arclength, pt.step) {
            Ok(c) => c,
            Err(e) => {
                self.stop = Some(CurveStop::Error(e.clone()));
                self.done = true;
                return Some(Err(e));
            }
        };
        // turning points in p2: the engine's located folds of the augmented system
        let mut turns = Vec::new();
        for b in pt.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Fold && b.located) {
            match self.evaluate(&b.x, b.p, b.arclength, b.step) {
                Ok(c) => turns.push(c),
                Err(e) => {
                    self.stop = Some(CurveStop::Error(e.clone()));
                    self.done = true;
                    return Some(Err(e));
                }
            }
        }
        let cur = (pt, cp);
        let (mut special, mut at) = match self.prev.take() {
            Some(prev) => self.events(&prev, &cur),
            None => {
                // requested values met exactly by the start point
                let hit = |v: f64, p: f64| (p - v).abs() <= 1e-13 * v.abs().max(1.0);
                let p = &cur.1;
                let start_hits = self.settings.at_p2.iter().any(|&v| hit(v, p.p2)) || self.settings.at_p1.iter().any(|&v| hit(v, p.p1));
                (Vec::new(), if start_hits { vec![p.clone()] } else { Vec::new() })
            }
        };
        self.sys.refresh_borders(cur.0.x.as_slice(), cur.0.p);
        let mut point = cur.1.clone();
        if self.sys.kind() == CurveKind::Hopf && self.settings.stop_at_bogdanov_takens {
            if let Some(k) = special.iter().position(|s| s.kind == Codim2Kind::BogdanovTakens) {
                // the curve ends there: keep what lies before it, end on the BT point
                let bt = special[k].clone();
                special.retain(|s| s.point.arclength <= bt.point.arclength);
                at.retain(|p| p.arclength <= bt.point.arclength);
                turns.retain(|p| p.arclength <= bt.point.arclength);
                point = bt.point.clone();
                self.stop = Some(CurveStop::BogdanovTakens);
            }
        }
        if self.stop.is_none() {
            if point.p1 < self.settings.p1_min || point.p1 > self.settings.p1_max {
                self.stop = Some(CurveStop::P1Bound);
            } else if let Some(r) = self.inner.stop_reason() {
                self.stop = Some(match r {
                    StopReason::ParameterBound => CurveStop::P2Bound,
                    StopReason::MaxSteps => CurveStop::MaxSteps,
                    StopReason::Error(e) => CurveStop::Error(e.clone()),
                });
            }
        }
        self.prev = Some(cur);
        Some(Ok(CurveStep { point, special, at, turns }))
    }

    /// Run to the end and collect the curve (a mid-run error ends the run and
    /// is recorded in [`Curve::stop`]).
    pub fn run(mut self) -> Curve<P::N> {
        let mut points = Vec::new();
        let mut special = Vec::new();
        let mut at = Vec::new();
        let mut turns = Vec::new();
        while let Some(r) = self.next_step() {
            match r {
                Ok(s) => {
                    points.push(s.point);
                    special.extend(s.special);
                    at.extend(s.at);
                    turns.extend(s.turns);
                }
                Err(_) => break,
            }
        }
        Curve { kind: self.sys.kind(), points, special, at, turns, stop: self.stop.clone().unwrap_or(CurveStop::MaxSteps) }
    }
}

impl<P: Problem2> Iterator for CurveContinuation<'_, '_, P>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    type Item = Result<CurveStep<P::N>>;
    fn next(&mut self) -> Option<Self::Item> {
        self.next_step()
    }
}

/// Continue the curve of `kind` through `start` (both senses of `p2` with
/// [`Direction::Forward`] then [`Direction::Backward`] if `both` is set; the
/// backward half reversed and prepended, so the points run in one sense).
///
/// Errors only where the start itself fails (bad settings, a start that does
/// not correct onto the curve); a run that stops early keeps its points and
/// records why in [`Curve::stop`].
pub fn continue_curve<P: Problem2>(problem: &P, kind: CurveKind, start: &CurveStart<P::N>, settings: &CurveSettings, both: bool) -> Result<Curve<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let sys = CurveSystem::new(problem, kind)?;
    continue_system(&sys, start, settings, both)
}

/// [`continue_curve`] for a prepared system (e.g. [`CurveSystem::symmetric`]).
pub fn continue_system<P: Problem2>(sys: &CurveSystem<'_, P>, start: &CurveStart<P::N>, settings: &CurveSettings, both: bool) -> Result<Curve<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let mut fw = settings.clone();
    fw.continuation.direction = if both { Direction::Forward } else { settings.continuation.direction };
    let first = CurveContinuation::new(sys, start, fw)?.run();
    if !both {
        return Ok(first);
    }
    let mut bw = settings.clone();
    bw.continuation.direction = Direction::Backward;
    let second = CurveContinuation::new(sys, start, bw)?.run();
    let mut points: Vec<CurvePoint<P::N>> = second.points.into_iter().skip(1).rev().collect();
    let mut special: Vec<Codim2Point<P::N>> = second.special.into_iter().rev().collect();
    let mut at: Vec<CurvePoint<P::N>> = second.at.into_iter().rev().collect();
    let mut turns: Vec<CurvePoint<P::N>> = second.turns.into_iter().rev().collect();
    for p in points.iter_mut().chain(at.iter_mut()).chain(turns.iter_mut()).chain(special.iter_mut().map(|s| &mut s.point)) {
        p.arclength = -p.arclength;
    }
    points.extend(first.points);
    special.extend(first.special);
    at.extend(first.at);
    turns.extend(first.turns);
    Ok(Curve { kind: first.kind, points, special, at, turns, stop: first.stop })
}

/// A start on the Hopf curve born at a Bogdanov–Takens point `bt` (of a fold
/// curve): one-parameter continuation in `p1` at `p2 = bt.p2 ± offset` from
/// the BT state, and the Hopf point found nearest to the BT point. Returns the
/// start and the sense in `p2` that leads away from the BT point.
pub fn hopf_start_near_bogdanov_takens<P: Problem2>(problem: &P, bt: &CurvePoint<P::N>, offset: f64, p1_half_width: f64) -> Result<(CurveStart<P::N>, Direction)>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    if !(offset.is_finite() && offset > 0.0 && p1_half_width.is_finite() && p1_half_width > 0.0) {
        return Err(ContinuationError::InvalidSettings { field: "offset", reason: "offset and p1_half_width must be finite and > 0".into() });
    }
    let mut best: Option<(f64, CurveStart<P::N>, Direction)> = None;
    for (sgn, dir) in [(1.0, Direction::Forward), (-1.0, Direction::Backward)] {
        let p2 = bt.p2 + sgn * offset;
        let frozen = Freeze::first(problem, p2);
        // start just off the BT value of p1 (a Hopf point exactly at the
        // start would not be seen as a sign change), both ways
        for (p1_start, d) in [(-1e-6, Direction::Forward), (1e-6, Direction::Backward), (1e-6, Direction::Forward), (-1e-6, Direction::Backward)] {
            let p1_start = bt.p1 + p1_start * p1_half_width;
            let cs = ContinuationSettings {
                p_min: bt.p1 - p1_half_width,
                p_max: bt.p1 + p1_half_width,
                ds: (p1_half_width * 1e-2).min(0.01),
                ds_max: p1_half_width * 0.1,
                ds_min: 1e-12,
                direction: d,
                max_steps: 400,
                ..Default::default()
            };
            let Ok(run) = Continuation::new(&frozen, &bt.x, p1_start, cs) else { continue };
            let branch = run.run();
            for b in branch.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Hopf) {
                let dist = (b.p - bt.p1).abs() + (&b.x - &bt.x).norm();
                if best.as_ref().is_none_or(|(d0, _, _)| dist < *d0) {
                    best = Some((dist, CurveStart::from_bifurcation(b, p2), dir));
                }
            }
        }
    }
    best.map(|(_, s, d)| (s, d)).ok_or(ContinuationError::BranchSwitchFailed {
        reason: "no Hopf point found next to the Bogdanov-Takens point (try another offset)".into(),
    })
}
