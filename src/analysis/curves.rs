//! The swimmer's curves in two parameters: `omega_0` (the tumbling-to-helical
//! pitchfork) and the step-out (Hopf or fold) as functions of the joint
//! stiffness `alpha`, continued by [`crate::continuation::codim2`].

use super::diagram::{bifurcation_diagram, DiagramSettings, StepOut};
use super::error::AnalysisError;
use super::problem::SwimmerProblem;
use crate::continuation::Problem;
use crate::branches::{omega_0, tumbling_phase, TumblingState};
use crate::continuation::codim2::{
    continue_system, Codim2Kind, Codim2Point, Curve, CurveKind, CurvePoint, CurveSettings, CurveStart, CurveStop, CurveSystem, Freeze, Problem2,
};
use crate::continuation::{first_lyapunov_coefficient, BifurcationKind, ContinuationError, ContinuationSettings, Direction, DualScalar};
use crate::model::chart::{rot_x, rot_z};
use crate::model::resistance::LinkDragOf;
use crate::model::{DragCoefficients, ExpChart, FieldInput, FieldInputs, LinkDrag, Params, PhysicalParams, ReducedResistance, Swimmer};
use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector3, Vector4};

/// The second parameter of a swimmer curve (the first is always the field
/// frequency `omega`), and the coordinate `p2` it is continued in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CurveParam {
    /// Joint stiffness `alpha = k / (b m) > 0`, continued in `p2 = ln alpha`.
    Alpha,
    /// Tail-to-head length ratio `eta = l_2 / l_1 > 0` with slender links
    /// ([`crate::model::Params::slender`]: tail `c_t = eta`, `c_n = 2 eta`,
    /// `d_t = 0`, `d_n = eta^3 / 6`), continued in `p2 = ln eta`.
    Eta,
    /// Axial field component `h` (finite), continued in `p2 = h`.
    H,
    /// Tail-to-head length ratio `eta = l_2 / l_1` of the physical swimmer
    /// `pp`: the tail a prolate spheroid of length `eta l_1` (its radius, the
    /// head and the fluid those of `pp`), its drag the spheroid drag in the
    /// dual scalar ([`PhysicalParams::tail_drag_of`]); continued in `p2 = ln eta`.
    EtaSpheroid(PhysicalParams),
    /// A homotopy of the frame-rotation coefficient `a_3` between the model
    /// variants: `t ∈ [0, 1]`, `a_3(t) = (1 - t) a_3^fp + t a_3^printed`
    /// ([`crate::model::FieldInputs::a3_blend`]; `t = 0` first principles,
    /// `t = 1` the paper's printed model), the drag kept; continued in `p2 = t`.
    A3,
    /// A homotopy of the drag coefficients: `s ∈ [0, 1]` blends the model's
    /// own drag (`s = 0`) into the given one (`s = 1`),
    /// `drag(s) = (1 - s) drag_0 + s drag_1` coefficient by coefficient
    /// (head and tail), continued in `p2 = s`.
    Drag(DragCoefficients),
}

impl CurveParam {
    /// `"alpha"`, `"eta"` or `"h"`.
    pub fn name(self) -> &'static str {
        match self {
            CurveParam::Alpha => "alpha",
            CurveParam::Eta | CurveParam::EtaSpheroid(_) => "eta",
            CurveParam::H => "h",
            CurveParam::Drag(_) => "drag",
            CurveParam::A3 => "a3",
        }
    }

    /// The continuation coordinate `p2` of a parameter value (`ln v` or `v`).
    pub fn to_p2(self, v: f64) -> f64 {
        match self {
            CurveParam::Alpha | CurveParam::Eta | CurveParam::EtaSpheroid(_) => v.ln(),
            CurveParam::H | CurveParam::Drag(_) | CurveParam::A3 => v,
        }
    }

    /// The parameter value of a continuation coordinate `p2`.
    pub fn from_p2(self, p2: f64) -> f64 {
        match self {
            CurveParam::Alpha | CurveParam::Eta | CurveParam::EtaSpheroid(_) => p2.exp(),
            CurveParam::H | CurveParam::Drag(_) | CurveParam::A3 => p2,
        }
    }

    /// `v` lies in the parameter's domain (`> 0` and finite for `alpha`,
    /// `eta`; finite for `h`; `[0, 1]` for the drag homotopy; for the
    /// spheroid tail also a tail longer than its diameter, `eta l_1 > 2 r_2`).
    pub fn admits(self, v: f64) -> bool {
        match self {
            CurveParam::Alpha | CurveParam::Eta => v.is_finite() && v > 0.0,
            CurveParam::EtaSpheroid(pp) => v.is_finite() && v > 0.0 && v * pp.l1 > 2.0 * pp.radius2,
            CurveParam::H => v.is_finite(),
            CurveParam::Drag(_) | CurveParam::A3 => (0.0..=1.0).contains(&v),
        }
    }

    /// The model `sw` with this parameter set to `v` (its variant kept).
    ///
    /// Errors: `v` outside the domain, and for [`CurveParam::Eta`] a model
    /// whose drag is not the slender drag of its own `eta` (a tail of another
    /// shape has no rule for how its drag scales with its length), and for
    /// [`CurveParam::EtaSpheroid`] a model whose tail drag is not the
    /// spheroid drag of `pp` at its own `eta`.
    pub fn swimmer_at(self, sw: &Swimmer, v: f64) -> Result<Swimmer, AnalysisError> {
        if !self.admits(v) {
            return Err(AnalysisError::InvalidSettings { field: "value", reason: "the parameter value is outside its domain" });
        }
        let mut p: Params = *sw.params();
        match self {
            CurveParam::Alpha => p.alpha = v,
            CurveParam::H => p.h = v,
            CurveParam::Eta => {
                check_slender(sw)?;
                p = Params::slender(p.alpha, p.omega, v, p.h)?;
            }
            CurveParam::EtaSpheroid(pp) => {
                check_spheroid(sw, &pp)?;
                let t = pp.tail_drag_of(v);
                p.eta = v;
                p.drag.tail = LinkDrag { c_t: t.c_t, c_n: t.c_n, d_t: t.d_t, d_n: t.d_n };
            }
            CurveParam::Drag(target) => p.drag = blend_drag(&p.drag, &target, v),
            CurveParam::A3 => {
                let variant = match v {
                    0.0 => crate::model::ModelVariant::FirstPrinciples,
                    1.0 => crate::model::ModelVariant::PaperPrinted,
                    _ => return Err(AnalysisError::InvalidSettings { field: "value", reason: "the a_3 homotopy is a model variant only at t = 0 (first principles) and t = 1 (printed)" }),
                };
                return Ok(Swimmer::new(p, variant)?);
            }
        }
        Ok(Swimmer::new(p, sw.variant())?)
    }
}

fn check_spheroid(sw: &Swimmer, pp: &PhysicalParams) -> Result<(), AnalysisError> {
    let p = sw.params();
    let t = pp.tail_drag_of(p.eta);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-300);
    let own = &p.drag.tail;
    if !(close(own.c_t, t.c_t) && close(own.c_n, t.c_n) && close(own.d_t, t.d_t) && close(own.d_n, t.d_n)) {
        return Err(AnalysisError::InvalidSettings { field: "eta", reason: "the model's tail drag is not the spheroid drag of these physical parameters at its eta" });
    }
    Ok(())
}

fn blend_link(a: &LinkDrag, b: &LinkDrag, s: f64) -> LinkDrag {
    let l = |x: f64, y: f64| x + s * (y - x);
    LinkDrag { c_t: l(a.c_t, b.c_t), c_n: l(a.c_n, b.c_n), d_t: l(a.d_t, b.d_t), d_n: l(a.d_n, b.d_n) }
}

/// `(1 - s) a + s b`, coefficient by coefficient.
fn blend_drag(a: &DragCoefficients, b: &DragCoefficients, s: f64) -> DragCoefficients {
    DragCoefficients { head: blend_link(&a.head, &b.head, s), tail: blend_link(&a.tail, &b.tail, s) }
}

fn blend_link_of<D: DualScalar>(a: &LinkDrag, b: &LinkDrag, s: D) -> LinkDragOf<D> {
    let l = |x: f64, y: f64| D::from(x) + s * (y - x);
    LinkDragOf { c_t: l(a.c_t, b.c_t), c_n: l(a.c_n, b.c_n), d_t: l(a.d_t, b.d_t), d_n: l(a.d_n, b.d_n) }
}

fn check_slender(sw: &Swimmer) -> Result<(), AnalysisError> {
    if sw.params().drag != DragCoefficients::slender(sw.params().eta) {
        return Err(AnalysisError::InvalidSettings { field: "eta", reason: "curves in eta need the slender drag of Params::slender (the tail's drag scales with its length)" });
    }
    Ok(())
}

/// The swimmer's field as a two-parameter problem in `(ln omega, p2)`:
/// `x' = f(x, omega, q)` with `x = (u_1, u_2, u_3, delta)` in an
/// exponential chart ([`super::SwimmerProblem`]), `p1 = ln omega`, and `p2`
/// the coordinate of the [`CurveParam`] `q` (`ln alpha`, `ln eta` or `h`).
///
/// * `alpha` and `h` enter the body balance only through its right-hand
///   side (the elastic torque `-alpha delta`, the field `(1, 0, h)`): the
///   field is evaluated with them as dual scalars
///   ([`crate::model::Swimmer::regular_field_of`]).
/// * `eta` enters the resistance (the tail's length and its slender drag):
///   the reduced resistance is built with `eta` as the dual scalar
///   ([`crate::model::ReducedResistance::new_of`]).
///
/// Either way the derivatives in `q` come from the same dual numbers as
/// those in `x` and `omega`: no finite differences.
#[derive(Debug, Clone, Copy)]
pub struct SwimmerProblem2 {
    param: CurveParam,
    base: Swimmer,
    /// The drag homotopy's ends `s = 0`, `1` (the base model otherwise).
    zero: Swimmer,
    one: Swimmer,
    /// The orientation chart.
    pub chart: ExpChart,
    /// Return `f / omega` (time in field periods over `2 pi`): the same
    /// equilibria, folds, branch points and Hopf points with residuals of
    /// order one at every `omega`. A Hopf point's crossing frequency becomes
    /// `|Im lambda| / omega`, of order one where `|Im lambda|` grows with
    /// `omega` (the arclength of a Hopf curve to high frequency then counts
    /// `ln omega`, not `|Im lambda|`); `l1` (Kuznetsov's normalisation) is
    /// invariant under this time rescaling. Used for `omega_0` and the Hopf
    /// step-out curves (whose points report `|Im lambda|` of `f`).
    pub per_omega: bool,
}

/// The problem in `(ln omega, ln alpha)` ([`SwimmerProblem2`] with [`CurveParam::Alpha`]).
pub type AlphaProblem = SwimmerProblem2;

impl SwimmerProblem2 {
    /// The model of `sw` in `(ln omega, ln alpha)` (its own `alpha` and
    /// `omega` are replaced by the parameters) in `chart`.
    pub fn new(sw: &Swimmer, chart: ExpChart) -> Result<Self, AnalysisError> {
        Self::with_param(sw, CurveParam::Alpha, chart)
    }

    /// The model of `sw` in `(ln omega, p2)` of `param` (its own `omega` and
    /// value of `param` are replaced by the parameters) in `chart`.
    pub fn with_param(sw: &Swimmer, param: CurveParam, chart: ExpChart) -> Result<Self, AnalysisError> {
        let (zero, one) = match param {
            CurveParam::Alpha | CurveParam::H | CurveParam::A3 => (*sw, *sw),
            CurveParam::Eta => {
                check_slender(sw)?;
                (*sw, *sw)
            }
            CurveParam::EtaSpheroid(pp) => {
                check_spheroid(sw, &pp)?;
                (*sw, *sw)
            }
            CurveParam::Drag(target) => {
                let mut p = *sw.params();
                p.drag = target;
                (*sw, Swimmer::new(p, sw.variant())?)
            }
        };
        Ok(SwimmerProblem2 { param, base: *sw, zero, one, chart, per_omega: false })
    }

    /// The same problem in another chart.
    pub fn in_chart(&self, chart: ExpChart) -> Self {
        SwimmerProblem2 { chart, ..*self }
    }

    /// The curve parameter.
    pub fn param(&self) -> CurveParam {
        self.param
    }
}

impl Problem2 for SwimmerProblem2 {
    type N = Const<4>;
    fn dim(&self) -> Const<4> {
        Const::<4>
    }
    fn residual2<D: DualScalar>(&self, x: &OVector<D, Const<4>>, ln_omega: D, p2: D) -> OVector<D, Const<4>>
    where
        DefaultAllocator: Allocator<Const<4>>,
    {
        let omega = ln_omega.exp();
        let nan = || Vector4::repeat(D::from(f64::NAN));
        let f = match self.param {
            CurveParam::Alpha | CurveParam::H => {
                let own = self.base.inputs();
                let inp = if self.param == CurveParam::Alpha { FieldInputs { alpha: p2.exp(), ..own } } else { FieldInputs { h: p2, ..own } };
                let Ok(rr) = self.base.resistance(x[3]) else { return nan() };
                let Ok(f) = self.base.regular_field_of(&self.chart, x, omega, &rr, &inp) else { return nan() };
                f
            }
            CurveParam::A3 => {
                let inp = FieldInputs { a3_blend: Some(p2), ..self.base.inputs() };
                let Ok(rr) = self.base.resistance(x[3]) else { return nan() };
                let Ok(f) = self.base.regular_field_of(&self.chart, x, omega, &rr, &inp) else { return nan() };
                f
            }
            CurveParam::Eta | CurveParam::EtaSpheroid(_) => {
                let eta = p2.exp();
                let head = LinkDragOf::constant(&self.base.params().drag.head);
                let tail = match self.param {
                    CurveParam::EtaSpheroid(pp) => pp.tail_drag_of(eta),
                    _ => LinkDragOf::slender(eta, eta),
                };
                let Some(rr) = ReducedResistance::new_of(&head, &tail, eta, x[3]) else { return nan() };
                let Ok(f) = self.base.regular_field_with(&self.chart, x, omega, &rr) else { return nan() };
                f
            }
            CurveParam::Drag(_) => {
                let (d0, d1) = (&self.zero.params().drag, &self.one.params().drag);
                let head = blend_link_of(&d0.head, &d1.head, p2);
                let tail = blend_link_of(&d0.tail, &d1.tail, p2);
                let eta = D::from(self.base.params().eta);
                let Some(rr) = ReducedResistance::new_of(&head, &tail, eta, x[3]) else { return nan() };
                let Ok(f) = self.base.regular_field_with(&self.chart, x, omega, &rr) else { return nan() };
                f
            }
        };
        if self.per_omega {
            f / omega
        } else {
            f
        }
    }
    /// For `alpha`, `h` and the `a_3` blend `t` (inputs of the balance's
    /// right-hand side only):
    /// the chain rule through the body balance
    /// ([`Swimmer::regular_linearization_of`] in the dual scalar, with the
    /// derivative in the input), `f_{ln omega} = omega f_omega`,
    /// `f_{ln alpha} = alpha f_alpha`, and for `per_omega`
    /// `(f / omega)_{ln omega} = f_omega - f / omega`. `None` for `eta` and
    /// the drag homotopy (they enter the resistance).
    fn jacobian2<D: DualScalar>(&self, x: &OVector<D, Const<4>>, ln_omega: D, p2: D) -> Option<(OVector<D, Const<4>>, Vec<D>)>
    where
        DefaultAllocator: Allocator<Const<4>>,
    {
        let own = self.base.inputs();
        let (inp, input, dq) = match self.param {
            CurveParam::Alpha => {
                let alpha = p2.exp();
                (FieldInputs { alpha, ..own }, FieldInput::Alpha, alpha)
            }
            CurveParam::H => (FieldInputs { h: p2, ..own }, FieldInput::H, D::one()),
            CurveParam::A3 => (FieldInputs { a3_blend: Some(p2), ..own }, FieldInput::A3Blend, D::one()),
            _ => return None,
        };
        let omega = ln_omega.exp();
        let Ok((mut f, mut fx, fo, fq)) = self.base.regular_linearization_of(&self.chart, x, omega, &inp, Some(input)) else {
            return Some((Vector4::repeat(D::from(f64::NAN)), vec![D::from(f64::NAN); 24]));
        };
        let (mut fl, mut fp2) = (fo * omega, fq * dq);
        if self.per_omega {
            let r = omega.recip();
            f *= r;
            fx *= r;
            fl = fo - f;
            fp2 *= r;
        }
        let mut j = Vec::with_capacity(24);
        for i in 0..4 {
            j.extend((0..4).map(|k| fx[(i, k)]));
            j.push(fl[i]);
            j.push(fp2[i]);
        }
        Some((f, j))
    }
    fn validate2(&self, x: &OVector<f64, Const<4>>, ln_omega: f64, p2: f64) -> Result<(), String>
    where
        DefaultAllocator: Allocator<Const<4>>,
    {
        // (the homotopy may step just past s = 0 or 1 before the bound stops it)
        let inside = match self.param {
            CurveParam::Drag(_) | CurveParam::A3 => p2.is_finite(),
            q => q.admits(q.from_p2(p2)),
        };
        if !inside {
            return Err(format!("{} left its domain", self.param.name()));
        }
        // the one-parameter problem's domain: chart ball, |delta| < pi
        SwimmerProblem::new(self.base, self.chart).validate(x, ln_omega.exp())
    }
    fn name(&self) -> &str {
        match self.param {
            CurveParam::Alpha => "two-link swimmer in (ln omega, ln alpha)",
            CurveParam::Eta => "two-link swimmer in (ln omega, ln eta)",
            CurveParam::EtaSpheroid(_) => "two-link swimmer in (ln omega, ln eta), spheroid tail",
            CurveParam::H => "two-link swimmer in (ln omega, h)",
            CurveParam::Drag(_) => "two-link swimmer in (ln omega, drag homotopy s)",
            CurveParam::A3 => "two-link swimmer in (ln omega, a_3 homotopy t)",
        }
    }
}

/// One point of a swimmer curve, in the swimmer's variables.
#[derive(Debug, Clone, PartialEq)]
pub struct SwimmerCurvePoint {
    /// The curve parameter's value (`alpha`, `eta` or `h`).
    pub value: f64,
    /// Field frequency `omega = Omega t_m` of the bifurcation.
    pub omega: f64,
    /// Joint angle there (rad).
    pub delta: f64,
    /// `"pitchfork"`, `"hopf"` or `"fold"`.
    pub kind: &'static str,
    /// Hopf points: the crossing frequency `|Im lambda|` (units `1/t_m`).
    pub imag: Option<f64>,
    /// Hopf points: the first Lyapunov coefficient.
    pub l1: Option<f64>,
}

/// A codimension-two point of a swimmer curve.
#[derive(Debug, Clone, PartialEq)]
pub struct SwimmerSpecialPoint {
    /// `"cusp"`, `"bogdanov-takens"`, `"fold-hopf"`, `"generalized-hopf"`, `"double-hopf"`.
    pub kind: &'static str,
    /// The curve parameter there.
    pub value: f64,
    /// The field frequency there.
    pub omega: f64,
    /// Joint angle there.
    pub delta: f64,
}

/// A continued swimmer curve over one parameter ([`CurveParam`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SwimmerCurve {
    /// `"omega0"` or `"step-out"`.
    pub kind: &'static str,
    /// The parameter along the curve.
    pub param: CurveParam,
    /// Points along the curve, in increasing parameter where the curve is a graph.
    pub points: Vec<SwimmerCurvePoint>,
    /// One point exactly at each requested value reached.
    pub at: Vec<SwimmerCurvePoint>,
    /// Codimension-two points.
    pub special: Vec<SwimmerSpecialPoint>,
    /// Where the curve ended short of the range, and why.
    pub search_limit: Option<(f64, String)>,
    /// Where the curve turns back in its parameter (`d value / d arclength
    /// = 0`), located as folds of the curve's augmented system
    /// ([`SwimmerCurveSettings::locate_turns`]; empty otherwise), in order
    /// along the curve.
    pub turns: Vec<SwimmerCurvePoint>,
}

/// Settings of the swimmer curves.
#[derive(Debug, Clone, PartialEq)]
pub struct SwimmerCurveSettings {
    /// The parameter along the curve.
    pub param: CurveParam,
    /// Parameter range `[from, to]`, `from < to`, both in the parameter's
    /// domain ([`CurveParam::admits`]).
    pub from: f64,
    /// See `from`.
    pub to: f64,
    /// Values of the parameter at which a point is placed exactly.
    pub at: Vec<f64>,
    /// Arclength settings (in `(x, ln omega, p2)`; the bounds on `p2` are set from `from`, `to`).
    pub continuation: ContinuationSettings,
    /// The curve ends after its first point above this frequency (default: no bound).
    pub omega_max: f64,
    /// Locate the curve's turning points in the parameter
    /// ([`crate::continuation::codim2::CurveSettings::locate_turns`]; default `false`).
    pub locate_turns: bool,
}

impl SwimmerCurveSettings {
    /// `alpha` range `[from, to]` with the default step control.
    pub fn new(from: f64, to: f64) -> Self {
        Self::for_param(CurveParam::Alpha, from, to)
    }

    /// Range `[from, to]` of `param` with the default step control.
    pub fn for_param(param: CurveParam, from: f64, to: f64) -> Self {
        let (lo, hi) = (param.to_p2(from), param.to_p2(to));
        let bounds = if lo.is_finite() && hi.is_finite() && lo < hi { ContinuationSettings::within(lo, hi) } else { ContinuationSettings::within(0.0, 1.0) };
        let continuation = ContinuationSettings { ds: 0.02, ds_max: 0.3, ds_min: 1e-9, max_steps: 2000, ..bounds };
        SwimmerCurveSettings { param, from, to, at: Vec::new(), continuation, omega_max: f64::INFINITY, locate_turns: false }
    }

    fn p2_bounds(&self) -> (f64, f64) {
        let pad = 1e-9 * (1.0 + self.param.to_p2(self.to).abs().max(self.param.to_p2(self.from).abs()));
        (self.param.to_p2(self.from) - pad, self.param.to_p2(self.to) + pad)
    }

    fn validate(&self) -> Result<(), AnalysisError> {
        if !(self.param.admits(self.from) && self.param.admits(self.to)) {
            return Err(AnalysisError::InvalidSettings {
                field: "from/to",
                reason: match self.param {
                    CurveParam::H => "h bounds must be finite",
                    CurveParam::Drag(_) | CurveParam::A3 => "the homotopy parameter lies in [0, 1]",
                    _ => "alpha and eta bounds must be finite and > 0",
                },
            });
        }
        if self.from >= self.to {
            return Err(AnalysisError::InvalidSettings { field: "from/to", reason: "from must be < to" });
        }
        if self.omega_max.is_nan() || self.omega_max <= 0.0 {
            return Err(AnalysisError::InvalidSettings { field: "omega_max", reason: "must be > 0" });
        }
        if self.at.iter().any(|v| !(v.is_finite() && *v >= self.from && *v <= self.to)) {
            return Err(AnalysisError::InvalidSettings { field: "at", reason: "requested values must lie in [from, to]" });
        }
        Ok(())
    }

    /// `v` is `from` or `to` (to round-off).
    fn is_end(&self, v: f64) -> bool {
        let tol = 1e-12 * self.from.abs().max(self.to.abs());
        (v - self.from).abs() <= tol || (v - self.to).abs() <= tol
    }

    fn curve_settings(&self) -> CurveSettings {
        let mut cs = CurveSettings::default();
        cs.continuation = ContinuationSettings { detect: cs.continuation.detect, ..self.continuation.clone() };
        // stop just past the bounds (the requested values are placed exactly)
        (cs.continuation.p_min, cs.continuation.p_max) = self.p2_bounds();
        // the requested values and the range's ends (so the curve reaches them exactly)
        cs.at_p2 = self.at.iter().chain([self.from, self.to].iter()).map(|&v| self.param.to_p2(v)).collect();
        cs.p1_max = self.omega_max.ln();
        cs.locate_turns = self.locate_turns;
        cs
    }
}

/// A Hopf curve point's `l1` recomputed in the exponential chart centred at
/// the point (as [`super::SwimmerBifurcation::hopf`]: `l1`'s magnitude depends
/// on the coordinates, so it does not depend on where the curve re-centred
/// its chart); kept where that fails.
fn centred_l1(problem: &SwimmerProblem2, pt: &mut CurvePoint<Const<4>>) {
    let (Some(_), Some(omega)) = (pt.l1, pt.omega) else { return };
    let q = problem.chart.rotation(&Vector3::new(pt.x[0], pt.x[1], pt.x[2]));
    let centred = problem.in_chart(ExpChart::new(q));
    let x = Vector4::new(0.0, 0.0, 0.0, pt.x[3]);
    if let Ok(l1) = first_lyapunov_coefficient(&Freeze::first(&centred, pt.p2), &x, pt.p1, omega) {
        pt.l1 = Some(l1);
    }
}

/// The swimmer's point of a curve point of `problem` (a crossing frequency
/// of `f / omega` scaled back to that of `f`).
fn convert(p: &CurvePoint<Const<4>>, problem: &SwimmerProblem2, kind: &'static str) -> SwimmerCurvePoint {
    let omega = p.p1.exp();
    let imag = p.omega.map(|w| if problem.per_omega { w * omega } else { w });
    SwimmerCurvePoint { value: problem.param.from_p2(p.p2), omega, delta: p.x[3], kind, imag, l1: p.l1 }
}

pub(crate) fn stop_reason(stop: &CurveStop) -> Option<String> {
    match stop {
        CurveStop::P2Bound => None,
        CurveStop::P1Bound => Some("omega left its range".into()),
        CurveStop::MaxSteps => Some("step limit reached".into()),
        CurveStop::BogdanovTakens => Some("Bogdanov-Takens point: the Hopf curve ends".into()),
        CurveStop::Error(e) => Some(e.to_string()),
    }
}

/// How the augmented system is built from a problem.
#[derive(Clone, Copy)]
enum SystemKind {
    Full(CurveKind),
    Symmetric,
}

fn make_system(problem: &SwimmerProblem2, kind: SystemKind) -> Result<CurveSystem<'_, SwimmerProblem2>, AnalysisError> {
    Ok(match kind {
        SystemKind::Full(k) => CurveSystem::new(problem, k)?,
        SystemKind::Symmetric => CurveSystem::symmetric(problem, vec![2, 3], vec![0, 1])?,
    })
}

/// Most chart re-centrings in one direction of a curve.
const MAX_CHARTS: usize = 40;

type Half = (Vec<CurvePoint<Const<4>>>, Vec<CurvePoint<Const<4>>>, Vec<Codim2Point<Const<4>>>, Vec<CurvePoint<Const<4>>>, CurveStop);

/// One sense of the curve from `start`, re-centring the orientation chart at
/// the last point (and continuing from there) whenever the curve leaves it.
fn one_way(problem: &SwimmerProblem2, kind: SystemKind, start: &CurveStart<Const<4>>, cs: &CurveSettings, dir: Direction) -> Result<Half, AnalysisError> {
    let mut problem = *problem;
    let mut start = start.clone();
    let mut dir = dir;
    let (mut points, mut at, mut special, mut turns) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for chart_no in 0..MAX_CHARTS {
        let sys = make_system(&problem, kind)?;
        let mut s = cs.clone();
        s.continuation.direction = dir;
        let mut curve: Curve<Const<4>> = continue_system(&sys, &start, &s, false)?;
        for pt in curve.points.iter_mut().chain(curve.at.iter_mut()) {
            centred_l1(&problem, pt);
        }
        let skip = usize::from(chart_no > 0);
        points.extend(curve.points.iter().skip(skip).cloned());
        at.extend(curve.at.iter().cloned());
        special.extend(curve.special.iter().cloned());
        turns.extend(curve.turns.iter().cloned());
        let left_chart = matches!(&curve.stop, CurveStop::Error(ContinuationError::Domain(m)) if m.contains("orientation chart"));
        let n = curve.points.len();
        if !left_chart || n < 2 {
            if matches!(curve.stop, CurveStop::P2Bound) && n >= 2 {
                // the last step crossed the bound: the requested points on it
                // (the bound itself among them) precede the point past it
                let (a, b) = (curve.points[n - 2].arclength, curve.points[n - 1].arclength);
                let past = points.pop();
                points.extend(curve.at.iter().filter(|p| (p.arclength - a) * (b - p.arclength) > 0.0).cloned());
                points.extend(past);
            }
            return Ok((points, at, special, turns, curve.stop));
        }
        // restart from the last point in a chart centred there
        let last = &curve.points[n - 1];
        let prev = &curve.points[n - 2];
        let q = problem.chart.rotation(&Vector3::new(last.x[0], last.x[1], last.x[2]));
        problem = problem.in_chart(ExpChart::new(q));
        start = CurveStart { x: Vector4::new(0.0, 0.0, 0.0, last.x[3]), p1: last.p1, p2: last.p2, omega: last.omega.unwrap_or(0.0) };
        dir = if last.p2 >= prev.p2 { Direction::Forward } else { Direction::Backward };
        points.pop();
    }
    Err(AnalysisError::InvalidSettings { field: "charts", reason: "the curve needed more than 40 orientation charts" })
}

/// Continue from the start both ways (down to `from`, up to `to`) and merge.
fn both_ways(problem: &SwimmerProblem2, kind: SystemKind, start: &CurveStart<Const<4>>, s: &SwimmerCurveSettings, name: &'static str, point_kind: &'static str) -> Result<SwimmerCurve, AnalysisError> {
    let cs = s.curve_settings();
    let (fp, fa, fs, ft, fstop) = one_way(problem, kind, start, &cs, Direction::Forward)?;
    let (bp, ba, bs, bt, bstop) = one_way(problem, kind, start, &cs, Direction::Backward)?;
    let mut pts: Vec<CurvePoint<Const<4>>> = bp.into_iter().skip(1).rev().collect();
    pts.extend(fp);
    let param = s.param;
    let mut points: Vec<SwimmerCurvePoint> = pts.iter().map(|p| convert(p, problem, point_kind)).collect();
    let tol = 1e-12 * s.from.abs().max(s.to.abs());
    points.retain(|p| p.value >= s.from - tol && p.value <= s.to + tol);
    let mut at: Vec<SwimmerCurvePoint> = ba.iter().rev().chain(fa.iter()).map(|p| convert(p, problem, point_kind)).collect();
    at.dedup_by(|a, b| (a.value - b.value).abs() <= tol && (a.omega - b.omega).abs() <= 1e-9 * a.omega);
    // the range's ends are placed on the curve (in `points`), requested or not
    let requested = |v: f64| s.at.iter().any(|&a| (a - v).abs() <= tol);
    at.retain(|p| requested(p.value) || !s.is_end(p.value));
    let special = bs
        .iter()
        .rev()
        .chain(fs.iter())
        .filter(|c| c.located)
        .map(|c| SwimmerSpecialPoint { kind: c.kind.name(), value: param.from_p2(c.point.p2), omega: c.point.p1.exp(), delta: c.point.x[3] })
        .collect();
    let search_limit = match (stop_reason(&fstop), stop_reason(&bstop)) {
        (Some(r), _) => points.last().map(|p| (p.value, r)),
        (None, Some(r)) => points.first().map(|p| (p.value, r)),
        (None, None) => None,
    };
    let turns = bt.iter().rev().chain(ft.iter()).map(|p| convert(p, problem, point_kind)).collect();
    Ok(SwimmerCurve { kind: name, param, points, at, special, search_limit, turns })
}

/// `omega_0(alpha)` or `omega_0(eta)` (`settings.param`): the curve of
/// symmetry-breaking pitchforks where planar tumbling (`theta = pi`, `h = 0`)
/// loses stability to the helical branches, over `[from, to]`.
///
/// Continued in the invariant subspace of the reflection `z -> -z` (in the
/// chart centred at `R_x(pi)`: `u_1 = u_2 = 0`, the in-plane phase `u_3` and
/// `delta` free) with the bordered test function of the tilt block
/// `(u_1, u_2)` of `f_x`; started at the closed-form junction
/// ([`crate::branches::omega_0`]) at the parameter value `from`.
///
/// `h` as the parameter is an error: for `h != 0` there is no planar
/// tumbling; what replaces `omega_0` there are the folds of the conic
/// families ([`conic_fold_curves`]).
pub fn omega0_curve(sw: &Swimmer, settings: &SwimmerCurveSettings) -> Result<SwimmerCurve, AnalysisError> {
    settings.validate()?;
    if sw.params().h != 0.0 || settings.param == CurveParam::H {
        return Err(AnalysisError::NoTumbling { reason: "an axial field h != 0 lifts the swimmer out of the plane" });
    }
    let param = settings.param;
    let v0 = settings.from;
    let sw0 = param.swimmer_at(sw, v0)?;
    let j = omega_0(&sw0)?;
    // the tumbling state whose tilt block is singular there, in a chart
    // centred at it (`R_x(pi) R_z(beta - psi)` maps z to -z, so the chart
    // keeps the reflection diagonal: u_1, u_2 break it, u_3 and delta do not)
    let mut best: Option<(f64, AlphaProblem)> = None;
    for st in TumblingState::BOTH {
        let phase = tumbling_phase(&sw0, j.delta, j.omega, st)?; // beta - psi
        let chart = ExpChart::new(rot_x(std::f64::consts::PI) * rot_z(-phase));
        let problem = SwimmerProblem2 { per_omega: true, ..SwimmerProblem2::with_param(sw, param, chart)? };
        let x = Vector4::new(0.0, 0.0, 0.0, j.delta);
        let lin = crate::continuation::linearize(&Freeze::first(&problem, param.to_p2(v0)), &x, j.omega.ln());
        let det = lin.fx[(0, 0)] * lin.fx[(1, 1)] - lin.fx[(0, 1)] * lin.fx[(1, 0)];
        let scale = lin.fx.fixed_view::<2, 2>(0, 0).norm_squared().max(f64::MIN_POSITIVE);
        let r = (det / scale).abs();
        if best.as_ref().is_none_or(|(b, _)| r < *b) {
            best = Some((r, problem));
        }
    }
    let (_, problem) = best.ok_or(AnalysisError::NoTumbling { reason: "no tumbling state at omega_0" })?;
    let x = Vector4::new(0.0, 0.0, 0.0, j.delta);
    let start = CurveStart { x, p1: j.omega.ln(), p2: param.to_p2(v0), omega: 0.0 };
    both_ways(&problem, SystemKind::Symmetric, &start, settings, "omega0", "pitchfork")
}

/// The step-out curve `omega_s(q)` (`q = settings.param`) of the stable
/// helical branch born at `omega_0`: a Hopf curve (with `l1` at every point
/// and the generalised Hopf points located) or a fold curve, whichever the
/// one-parameter diagram finds at `q = start`; continued over `[from, to]`.
pub fn step_out_curve(sw: &Swimmer, start: f64, settings: &SwimmerCurveSettings) -> Result<SwimmerCurve, AnalysisError> {
    settings.validate()?;
    if !(start >= settings.from && start <= settings.to) {
        return Err(AnalysisError::InvalidSettings { field: "start", reason: "must lie in [from, to]" });
    }
    let param = settings.param;
    let sw0 = param.swimmer_at(sw, start)?;
    let not_found = AnalysisError::InvalidSettings { field: "start", reason: "no step-out at the start value (the stable branch stays stable)" };
    // h != 0: no planar tumbling, the stable conic family's step-out
    let (step_out, branch) = if sw0.params().h != 0.0 {
        let conic = super::conic_diagram(&sw0, &super::ConicSettings::default())?;
        let fam = conic.stable_families().find(|f| matches!(f.step_out, Some(StepOut::Hopf { .. } | StepOut::Fold { .. }))).ok_or(not_found.clone())?;
        (fam.step_out.clone().ok_or(not_found.clone())?, fam.branch.clone())
    } else {
        let diagram = bifurcation_diagram(&sw0, &DiagramSettings::default())?;
        let helical = diagram.stable_helical().ok_or(AnalysisError::InvalidSettings { field: "start", reason: "no stable helical branch" })?;
        (diagram.step_out.clone(), helical.branch.clone())
    };
    let (kind, omega_s) = match step_out {
        StepOut::Hopf { omega, .. } => (BifurcationKind::Hopf, omega),
        StepOut::Fold { omega, .. } => (BifurcationKind::Fold, omega),
        StepOut::NotFound { .. } => return Err(not_found),
    };
    let bif = branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == kind)
        .min_by(|a, b| (a.point.omega - omega_s).abs().total_cmp(&(b.point.omega - omega_s).abs()))
        .ok_or(AnalysisError::InvalidSettings { field: "start", reason: "step-out point not on the helical branch" })?;
    // Hopf curves in time units of the field (f / omega): the crossing
    // frequency, which grows like omega, stays of order one
    let per_omega = kind == BifurcationKind::Hopf;
    let problem = SwimmerProblem2 { per_omega, ..SwimmerProblem2::with_param(sw, param, bif.chart)? };
    let imag = bif.hopf.map(|h| h.omega / bif.raw.p).unwrap_or(0.0);
    let start = CurveStart { x: bif.raw.x, p1: bif.raw.p.ln(), p2: param.to_p2(start), omega: imag };
    let (ck, name) = if kind == BifurcationKind::Hopf { (CurveKind::Hopf, "hopf") } else { (CurveKind::Fold, "fold") };
    both_ways(&problem, SystemKind::Full(ck), &start, settings, "step-out", name)
}

/// The generalised Hopf points of a step-out curve (`l1 = 0`).
pub fn generalized_hopf_points(curve: &SwimmerCurve) -> Vec<&SwimmerSpecialPoint> {
    curve.special.iter().filter(|s| s.kind == Codim2Kind::GeneralizedHopf.name()).collect()
}

/// What replaces `omega_0` for an axial field `h > 0`: with no planar
/// tumbling the pitchfork unfolds, and the helical families end in folds
/// in `omega`. Each fold of the conic families at `h = settings.from`
/// ([`super::conic_diagram`] with `conic` at that `h`) is continued as a
/// fold curve in `(ln omega, h)` over `[from, to]` (cusps located on it);
/// two folds on one curve give one curve. `settings.param` must be
/// [`CurveParam::H`] and `from > 0`.
pub fn conic_fold_curves(sw: &Swimmer, conic: &super::ConicSettings, settings: &SwimmerCurveSettings) -> Result<Vec<SwimmerCurve>, AnalysisError> {
    settings.validate()?;
    if settings.param != CurveParam::H || settings.from <= 0.0 {
        return Err(AnalysisError::InvalidSettings { field: "param", reason: "the conic folds are curves in h over h > 0" });
    }
    let sw0 = CurveParam::H.swimmer_at(sw, settings.from)?;
    let diagram = super::conic_diagram(&sw0, conic)?;
    let mut s = settings.clone();
    if !s.at.contains(&settings.from) {
        s.at.push(settings.from);
    }
    let mut curves: Vec<SwimmerCurve> = Vec::new();
    let mut seen: Vec<f64> = Vec::new(); // omega at h = from of the folds already on a curve
    for fam in &diagram.families {
        for b in fam.branch.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Fold) {
            let w = b.raw.p;
            if seen.iter().any(|&o| (o - w).abs() <= 1e-6 * w) {
                continue;
            }
            let problem = SwimmerProblem2::with_param(sw, CurveParam::H, b.chart)?;
            let start = CurveStart { x: b.raw.x, p1: w.ln(), p2: settings.from, omega: 0.0 };
            let mut c = both_ways(&problem, SystemKind::Full(CurveKind::Fold), &start, &s, "omega0", "fold")?;
            let tol = 1e-9 * settings.from.abs().max(1.0);
            seen.extend(c.at.iter().filter(|p| (p.value - settings.from).abs() <= tol).map(|p| p.omega));
            seen.push(w);
            if !settings.at.contains(&settings.from) {
                c.at.retain(|p| (p.value - settings.from).abs() > tol);
            }
            curves.push(c);
        }
    }
    if curves.is_empty() {
        return Err(AnalysisError::InvalidSettings { field: "from", reason: "no fold of the conic families at h = from in the conic frequency range" });
    }
    Ok(curves)
}

/// A physical parameter of [`PhysicalParams`] whose step-out curve is
/// continued: `k` and `b` map onto `alpha = k / (b m)` at fixed
/// dimensionless drag, so their curve is the `alpha` curve in physical
/// units; `eta` changes the tail's spheroid drag ([`CurveParam::EtaSpheroid`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PhysicalParam {
    /// Joint stiffness `k` (N m): `alpha = k / (b m)`, `t_m` unchanged.
    K,
    /// Field amplitude `b` (T): `alpha = k / (b m)`, `t_m = c_t l_1^2 / (b m)`.
    B,
    /// Tail-to-head length ratio `eta = l_2 / l_1` (the tail's length
    /// changes, its radius, the head and `t_m` stay; `alpha` does not change).
    Eta,
}

impl PhysicalParam {
    /// `"k"`, `"b"` or `"eta"`.
    pub fn name(self) -> &'static str {
        match self {
            PhysicalParam::K => "k",
            PhysicalParam::B => "b",
            PhysicalParam::Eta => "eta",
        }
    }

    /// `alpha` at the value `v` of the parameter (the others from `pp`;
    /// `eta` leaves it at `pp`'s).
    pub fn alpha(self, pp: &PhysicalParams, v: f64) -> f64 {
        match self {
            PhysicalParam::K => v / (pp.b * pp.moment()),
            PhysicalParam::B => pp.k / (v * pp.moment()),
            PhysicalParam::Eta => pp.alpha(),
        }
    }

    /// The parameter's value at `alpha` (`eta`, which `alpha` does not
    /// determine: `pp`'s own).
    pub fn value(self, pp: &PhysicalParams, alpha: f64) -> f64 {
        match self {
            PhysicalParam::K => alpha * pp.b * pp.moment(),
            PhysicalParam::B => pp.k / (alpha * pp.moment()),
            PhysicalParam::Eta => pp.l2 / pp.l1,
        }
    }

    /// `pp` with the parameter set to `v`.
    pub fn set(self, pp: &PhysicalParams, v: f64) -> PhysicalParams {
        let mut q = *pp;
        match self {
            PhysicalParam::K => q.k = v,
            PhysicalParam::B => q.b = v,
            PhysicalParam::Eta => q.l2 = v * pp.l1,
        }
        q
    }
}

/// A step-out curve of the physical swimmer: the frequency in Hz against a
/// physical parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicalCurve {
    /// The parameter.
    pub param: PhysicalParam,
    /// The dimensionless curve; each point's `value` is the physical
    /// parameter's value (SI units), its `omega` dimensionless.
    pub curve: SwimmerCurve,
    /// Field frequency in Hz of each point of `curve.points`.
    pub f_hz: Vec<f64>,
    /// Field frequency in Hz of each point of `curve.at`.
    pub at_f_hz: Vec<f64>,
    /// Field frequency in Hz of each point of `curve.special`.
    pub special_f_hz: Vec<f64>,
}

/// The step-out of the physical swimmer `pp` (spheroid drag, the model of
/// `variant`) as a curve `f_s(v)` in Hz over the physical parameter `v` in
/// `[from, to]` (SI units), with a point exactly at each of `at`: for `k`
/// and `b` the dimensionless [`step_out_curve`] in `alpha` started at the
/// nominal `alpha` of `pp` (whose value of `param` must lie in `[from, to]`),
/// mapped by `alpha = k / (b m)` and `f = omega / (2 pi t_m)` (`t_m` at each
/// point's `b`); for `eta` the [`step_out_curve`] in
/// [`CurveParam::EtaSpheroid`] started at `pp`'s `eta`, `f = omega / (2 pi t_m)`
/// with the nominal `t_m` (the tail does not enter it).
pub fn physical_step_out_curve(pp: &PhysicalParams, variant: crate::model::ModelVariant, param: PhysicalParam, from: f64, to: f64, at: &[f64]) -> Result<PhysicalCurve, AnalysisError> {
    if !(from.is_finite() && to.is_finite() && from > 0.0 && from < to) {
        return Err(AnalysisError::InvalidSettings { field: "from/to", reason: "physical bounds must be finite with 0 < from < to" });
    }
    let nominal = match param {
        PhysicalParam::K => pp.k,
        PhysicalParam::B => pp.b,
        PhysicalParam::Eta => pp.l2 / pp.l1,
    };
    if !(nominal >= from && nominal <= to) {
        return Err(AnalysisError::InvalidSettings { field: "from/to", reason: "the nominal value of the parameter must lie in [from, to]" });
    }
    if at.iter().any(|v| !(v.is_finite() && *v >= from && *v <= to)) {
        return Err(AnalysisError::InvalidSettings { field: "at", reason: "requested values must lie in [from, to]" });
    }
    let sw = Swimmer::new(pp.to_params(1.0)?, variant)?;
    if param == PhysicalParam::Eta {
        let mut s = SwimmerCurveSettings::for_param(CurveParam::EtaSpheroid(*pp), from, to);
        s.at = at.to_vec();
        let curve = step_out_curve(&sw, nominal, &s)?;
        let units = pp.units()?;
        let f_hz = curve.points.iter().map(|p| units.hz(p.omega)).collect();
        let at_f_hz = curve.at.iter().map(|p| units.hz(p.omega)).collect();
        let special_f_hz = curve.special.iter().map(|p| units.hz(p.omega)).collect();
        return Ok(PhysicalCurve { param, curve, f_hz, at_f_hz, special_f_hz });
    }
    let (a1, a2) = (param.alpha(pp, from), param.alpha(pp, to));
    let mut s = SwimmerCurveSettings::new(a1.min(a2), a1.max(a2));
    s.at = at.iter().map(|&v| param.alpha(pp, v).clamp(s.from, s.to)).collect();
    let mut curve = step_out_curve(&sw, pp.alpha().clamp(s.from, s.to), &s)?;
    let hz = |alpha: f64, omega: f64| -> Result<f64, AnalysisError> { Ok(param.set(pp, param.value(pp, alpha)).units()?.hz(omega)) };
    let f_hz = curve.points.iter().map(|p| hz(p.value, p.omega)).collect::<Result<Vec<_>, _>>()?;
    let at_f_hz = curve.at.iter().map(|p| hz(p.value, p.omega)).collect::<Result<Vec<_>, _>>()?;
    let special_f_hz = curve.special.iter().map(|p| hz(p.value, p.omega)).collect::<Result<Vec<_>, _>>()?;
    for p in curve.points.iter_mut().chain(curve.at.iter_mut()) {
        p.value = param.value(pp, p.value);
    }
    for p in curve.special.iter_mut() {
        p.value = param.value(pp, p.value);
    }
    if let Some((v, _)) = curve.search_limit.as_mut() {
        *v = param.value(pp, *v);
    }
    // b runs opposite to alpha: keep the points in increasing parameter
    if param == PhysicalParam::B {
        let mut pts: Vec<(SwimmerCurvePoint, f64)> = curve.points.into_iter().zip(f_hz).rev().collect();
        let mut ats: Vec<(SwimmerCurvePoint, f64)> = curve.at.into_iter().zip(at_f_hz).rev().collect();
        pts.sort_by(|a, b| a.0.value.total_cmp(&b.0.value));
        ats.sort_by(|a, b| a.0.value.total_cmp(&b.0.value));
        let (p, f): (Vec<_>, Vec<_>) = pts.into_iter().unzip();
        let (a, af): (Vec<_>, Vec<_>) = ats.into_iter().unzip();
        curve.points = p;
        curve.at = a;
        curve.special.reverse();
        let mut sf = special_f_hz;
        sf.reverse();
        return Ok(PhysicalCurve { param, curve, f_hz: f, at_f_hz: af, special_f_hz: sf });
    }
    Ok(PhysicalCurve { param, curve, f_hz, at_f_hz, special_f_hz })
}
