//! The swimmer as a continuation [`Problem`]: the rotating-frame vector field
//! in exponential coordinates, continued in the field frequency `omega`.

use crate::continuation::{DualScalar, Linearization, Problem};
use crate::model::slip::SLIP_CHART_LIMIT;
use crate::model::{ExpChart, SlipChart, Swimmer};
use nalgebra::{allocator::Allocator, Const, DefaultAllocator, Matrix4, OVector, Vector3, Vector4};

/// Largest `|u|` accepted in a chart before the run stops (re-centre the chart there).
pub const CHART_RADIUS: f64 = 1.5;

/// `x' = f(x, omega)`, `x = (u_1, u_2, u_3, delta)` with the head orientation
/// relative to the rotating frame `Q = Q_0 exp([u]_x)` (see
/// [`crate::model::regular`]); the parameter is `omega = Omega t_m` and the
/// field is in units of `1/t_m`. Regular at the gimbal lock `theta = pi`.
///
/// Where the model is undefined (aligned links with `d_t = 0`, non-finite
/// input) the residual is NaN, which the engine reports as a typed error; the
/// domain check stops a run that leaves `|delta| < pi` (links through each
/// other) or the chart ball `|u| < CHART_RADIUS`.
#[derive(Debug, Clone, Copy)]
pub struct SwimmerProblem {
    /// The model (its own `omega` is ignored: the parameter is used instead).
    pub swimmer: Swimmer,
    /// The orientation chart.
    pub chart: ExpChart,
}

impl SwimmerProblem {
    /// A problem in the chart `chart`.
    pub fn new(swimmer: Swimmer, chart: ExpChart) -> Self {
        SwimmerProblem { swimmer, chart }
    }

    /// The same problem in a chart centred at the orientation of `x`
    /// (to continue a branch that leaves the current chart), and `x` in it (`u = 0`).
    pub fn recentred(&self, x: &Vector4<f64>) -> (Self, Vector4<f64>) {
        let q = self.chart.rotation(&Vector3::new(x[0], x[1], x[2]));
        (SwimmerProblem { swimmer: self.swimmer, chart: ExpChart::new(q) }, Vector4::new(0.0, 0.0, 0.0, x[3]))
    }
}

impl Problem for SwimmerProblem {
    type N = Const<4>;

    fn dim(&self) -> Const<4> {
        Const::<4>
    }

    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<4>>, p: D) -> OVector<D, Const<4>>
    where
        DefaultAllocator: Allocator<Const<4>>,
    {
        self.swimmer
            .regular_field_at(&self.chart, x, p)
            .unwrap_or_else(|_| Vector4::repeat(D::from(f64::NAN)))
    }

    /// Exact `f`, `f_x`, `f_omega` by the chain rule through the body balance
    /// ([`Swimmer::regular_linearization`]: the resistance, a function of
    /// `delta` only, in one `Dual64` pass instead of five); NaN where the
    /// model is undefined, as for the residual.
    fn linearize(&self, x: &OVector<f64, Const<4>>, p: f64) -> Linearization<Const<4>> {
        nan_or(self.swimmer.regular_linearization(&self.chart, x, p))
    }

    fn validate(&self, x: &OVector<f64, Const<4>>, p: f64) -> Result<(), String>
    where
        DefaultAllocator: Allocator<Const<4>>,
    {
        let u = Vector3::new(x[0], x[1], x[2]).norm();
        if u >= CHART_RADIUS {
            return Err(format!("left the orientation chart (|u| = {u:.3} >= {CHART_RADIUS})"));
        }
        shape_and_frequency(x[3], p)
    }

    fn name(&self) -> &str {
        "two-link swimmer (rotating frame, exponential chart)"
    }
}

/// A model linearisation as the engine's, NaN where the model is undefined.
#[allow(clippy::type_complexity)]
fn nan_or<E>(r: Result<(Vector4<f64>, Matrix4<f64>, Vector4<f64>), E>) -> Linearization<Const<4>> {
    match r {
        Ok((f, fx, fp)) => Linearization { f, fx, fp },
        Err(_) => Linearization { f: Vector4::repeat(f64::NAN), fx: Matrix4::repeat(f64::NAN), fp: Vector4::repeat(f64::NAN) },
    }
}

/// The domain checks common to both charts: `|delta| < pi` (the links do not
/// overlap) and a finite `omega`.
fn shape_and_frequency(delta: f64, omega: f64) -> Result<(), String> {
    if delta.abs() >= std::f64::consts::PI {
        return Err(format!("joint angle |delta| = {:.4} reached pi (links overlap)", delta.abs()));
    }
    if !omega.is_finite() {
        return Err("omega is not finite".into());
    }
    Ok(())
}

/// `x' = f(x, omega)` with `x = (gamma, a, b, delta)` in a [`SlipChart`]
/// (head orientation `Q = R_z(gamma) exp([(a, b, 0)]_x) Q_0` relative to the
/// rotating frame; see [`crate::model::slip`]), continued in `omega = Omega t_m`.
///
/// `f` is `2 pi`-periodic in the twist `gamma`, so an asynchronous motion in
/// which the head falls `k` turns behind the field per period is a periodic
/// orbit with the rotation `(-2 pi k, 0, 0, 0)`. The domain check stops a run
/// that leaves `|delta| < pi` or the chart's swing limit.
#[derive(Debug, Clone, Copy)]
pub struct SlipProblem {
    /// The model (its own `omega` is ignored: the parameter is used instead).
    pub swimmer: Swimmer,
    /// The orientation chart.
    pub chart: SlipChart,
}

impl SlipProblem {
    /// A problem in the chart `chart`.
    pub fn new(swimmer: Swimmer, chart: SlipChart) -> Self {
        SlipProblem { swimmer, chart }
    }
}

impl Problem for SlipProblem {
    type N = Const<4>;

    fn dim(&self) -> Const<4> {
        Const::<4>
    }

    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<4>>, p: D) -> OVector<D, Const<4>>
    where
        DefaultAllocator: Allocator<Const<4>>,
    {
        self.swimmer
            .slip_field_at(&self.chart, x, p)
            .unwrap_or_else(|_| Vector4::repeat(D::from(f64::NAN)))
    }

    /// Exact `f`, `f_x`, `f_omega` ([`Swimmer::slip_linearization`]: the
    /// resistance, a function of `delta` only, computed once); NaN where the
    /// model is undefined, as for the residual.
    fn linearize(&self, x: &OVector<f64, Const<4>>, p: f64) -> Linearization<Const<4>> {
        nan_or(self.swimmer.slip_linearization(&self.chart, x, p))
    }

    fn validate(&self, x: &OVector<f64, Const<4>>, p: f64) -> Result<(), String>
    where
        DefaultAllocator: Allocator<Const<4>>,
    {
        let s = SlipChart::swing(x.as_slice());
        if s >= SLIP_CHART_LIMIT {
            return Err(format!("left the slip chart (swing angle {s:.3} >= {SLIP_CHART_LIMIT})"));
        }
        shape_and_frequency(x[3], p)
    }

    fn name(&self) -> &str {
        "two-link swimmer (rotating frame, twist-swing slip chart)"
    }
}
