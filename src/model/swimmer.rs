//! The swimmer in the frame rotating with the field: body-frame balance.
//!
//! In the frame rotating with the field the field is constant,
//! `b_rot = (1, 0, h)` (units of `b`). With `Q` the head orientation relative
//! to that frame and `n = Q^T z` the rotation axis in body components, the head's
//! lab angular velocity is `w = w_rel + omega n`. Torque and joint-moment
//! balance (translation eliminated, [`ReducedResistance`]) read
//!
//! `R'(delta) (w_rel, delta') = F(Q, delta) - R_rot(delta) (omega n, 0)`,
//!
//! `F = (t_1 x Q^T b_rot, -alpha delta)`: magnetic torque on the head (moment
//! along `t_1 = x'`) and spring moment `-k delta` on the tail, in units of `b m`.
//! `R_rot = R'` for [`ModelVariant::FirstPrinciples`]; see [`ModelVariant`].
//! The head-centre velocity is `v = T(delta) (w, delta')` in body components,
//! `Q v` in the rotating frame (its `z` part is the lab `V_z`).

use super::error::ModelError;
use super::params::Params;
use super::resistance::ReducedResistance;
use super::scalar::{c, DualScalar};
use super::variant::ModelVariant;
use super::linalg;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector4};

/// A validated swimmer model: parameters plus variant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Swimmer {
    params: Params,
    variant: ModelVariant,
}

/// Rates of the swimmer in the rotating frame at one state.
#[derive(Debug, Clone, Copy)]
pub struct BodyRates<D: DualScalar> {
    /// Head angular velocity relative to the rotating frame, body components
    /// (`Q' = Q [w_rel]_x`), in units of `1/t_m`.
    pub w_rel: Vector3<D>,
    /// Joint rate `delta'` in `1/t_m`.
    pub delta_dot: D,
    /// Head-centre velocity in body components, units `l_1/t_m`.
    pub v_body: Vector3<D>,
}

/// The inputs of the field that two-parameter problems vary, as (dual)
/// scalars ([`Swimmer::body_rates_of`], [`Swimmer::regular_field_of`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldInputs<D: DualScalar> {
    /// Joint stiffness `alpha = k / (b m)`.
    pub alpha: D,
    /// Axial field component `h`.
    pub h: D,
    /// `Some(t)`: the frame-rotation coefficient blended between the
    /// variants, `a_3(t) = (1 - t) a_3^fp + t a_3^printed` (`a_4 = -a_3/2`
    /// still; `t = 0` first principles, `t = 1` printed), in place of the
    /// model's variant; `None`: the variant's own.
    pub a3_blend: Option<D>,
}

/// One of the [`FieldInputs`] that enter the body balance's right-hand side
/// only (not the resistance): the direction of the extra derivative of
/// [`Swimmer::regular_linearization_of`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldInput {
    /// The joint stiffness `alpha` (`g` has `-alpha delta` in its joint row).
    Alpha,
    /// The axial field `h` (`b_rot = (1, 0, h)`).
    H,
    /// The `a_3` blend `t` ([`FieldInputs::a3_blend`], which must be `Some`):
    /// it scales the `w_z` column of `R_rot` by `1 + t (a_3^printed / a_3^fp - 1)`.
    A3Blend,
}

impl Swimmer {
    /// A model; fails on invalid parameters.
    pub fn new(params: Params, variant: ModelVariant) -> Result<Self, ModelError> {
        params.validate()?;
        Ok(Swimmer { params, variant })
    }

    /// First-principles model of `params`.
    pub fn first_principles(params: Params) -> Result<Self, ModelError> {
        Self::new(params, ModelVariant::FirstPrinciples)
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The variant.
    pub fn variant(&self) -> ModelVariant {
        self.variant
    }

    /// The same model at another frequency `omega` (must be finite).
    pub fn with_omega(&self, omega: f64) -> Result<Self, ModelError> {
        Self::new(self.params.with_omega(omega), self.variant)
    }

    /// The reduced resistance at joint angle `delta`.
    pub fn resistance<D: DualScalar>(&self, delta: D) -> Result<ReducedResistance<D>, ModelError> {
        ReducedResistance::new(&self.params.drag, self.params.eta, delta)
            .ok_or(ModelError::Singular { reason: "translational resistance R_vv" })
    }

    /// The model's own [`FieldInputs`] as constants.
    pub fn inputs<D: DualScalar>(&self) -> FieldInputs<D> {
        FieldInputs { alpha: c::<D>(self.params.alpha), h: c::<D>(self.params.h), a3_blend: None }
    }

    /// Generalised forcing `F(Q, delta) = (x' x Q^T b_rot, -alpha delta)`.
    pub fn forcing<D: DualScalar>(&self, q: &Matrix3<D>, delta: D) -> Vector4<D> {
        self.forcing_of(q, delta, c::<D>(self.params.alpha), c::<D>(self.params.h))
    }

    /// [`Swimmer::forcing`] with the joint stiffness `alpha` and the axial
    /// field `h` given as (dual) scalars in place of the model's own.
    pub fn forcing_of<D: DualScalar>(&self, q: &Matrix3<D>, delta: D, alpha: D, h: D) -> Vector4<D> {
        let b_rot = Vector3::new(D::one(), D::zero(), h);
        let bb = q.transpose() * b_rot;
        // e_x x bb = (0, -bb_z, bb_y)
        Vector4::new(D::zero(), -bb[2], bb[1], -delta * alpha)
    }

    /// The frame-rotation coupling `R_rot(delta)` (equal to `R'` for first principles).
    pub fn rotation_coupling<D: DualScalar>(&self, rr: &ReducedResistance<D>, delta: D) -> SMatrix<D, 4, 4> {
        self.rotation_coupling_of(rr, delta, None)
    }

    /// [`Swimmer::rotation_coupling`] with `a_3` blended
    /// ([`FieldInputs::a3_blend`]) in place of the variant's, if given.
    pub fn rotation_coupling_of<D: DualScalar>(&self, rr: &ReducedResistance<D>, delta: D, a3_blend: Option<D>) -> SMatrix<D, 4, 4> {
        let mut m = rr.rotational;
        let s = match a3_blend {
            // a_3(t) / a_3^fp = 1 + t (a_3^printed / a_3^fp - 1)
            Some(t) => Some(t * (ModelVariant::PaperPrinted.rotation_scale(delta) - 1.0) + 1.0),
            None if self.variant != ModelVariant::FirstPrinciples => Some(self.variant.rotation_scale(delta)),
            None => None,
        };
        if let Some(s) = s {
            m[(2, 2)] *= s;
            m[(3, 2)] *= s;
        }
        m
    }

    /// Right-hand side of the Euler-chart system in body rows:
    /// `g_body = F - R_rot (omega n, 0)`, `n = Q^T z`, at the model's `omega`.
    pub fn body_rhs<D: DualScalar>(&self, rr: &ReducedResistance<D>, q: &Matrix3<D>, delta: D) -> Vector4<D> {
        self.body_rhs_at(rr, q, delta, c::<D>(self.params.omega))
    }

    /// [`Swimmer::body_rhs`] at a frequency `omega` given as a (dual) scalar,
    /// so that derivatives with respect to `omega` come out exactly.
    pub fn body_rhs_at<D: DualScalar>(&self, rr: &ReducedResistance<D>, q: &Matrix3<D>, delta: D, omega: D) -> Vector4<D> {
        self.body_rhs_of(rr, q, delta, omega, &self.inputs())
    }

    /// [`Swimmer::body_rhs_at`] with the [`FieldInputs`] `inp` in place of the model's own.
    pub fn body_rhs_of<D: DualScalar>(&self, rr: &ReducedResistance<D>, q: &Matrix3<D>, delta: D, omega: D, inp: &FieldInputs<D>) -> Vector4<D> {
        let n = Vector3::new(q[(2, 0)], q[(2, 1)], q[(2, 2)]) * omega;
        let rot = self.rotation_coupling_of(rr, delta, inp.a3_blend) * Vector4::new(n[0], n[1], n[2], D::zero());
        self.forcing_of(q, delta, inp.alpha, inp.h) - rot
    }

    /// Rates at orientation `q` (relative to the rotating frame) and joint
    /// angle `delta`: solves the balance of the module documentation.
    ///
    /// Errors: non-finite inputs ([`ModelError::NonFiniteState`]), `q` not a
    /// rotation ([`ModelError::NotARotation`]), a singular balance, and rates
    /// that overflow ([`ModelError::OutOfRange`], e.g. `alpha`, `h` or `omega` near `1e308`).
    pub fn body_rates<D: DualScalar>(&self, q: &Matrix3<D>, delta: D) -> Result<BodyRates<D>, ModelError> {
        self.body_rates_at(q, delta, c::<D>(self.params.omega))
    }

    /// [`Swimmer::body_rates`] at a frequency `omega` given as a (dual) scalar.
    pub fn body_rates_at<D: DualScalar>(&self, q: &Matrix3<D>, delta: D, omega: D) -> Result<BodyRates<D>, ModelError> {
        check_finite("delta", delta.re())?;
        let rr = self.resistance(delta)?;
        self.body_rates_with(&rr, q, delta, omega)
    }

    /// [`Swimmer::body_rates_at`] with a given reduced resistance `rr` at
    /// `delta` (e.g. [`ReducedResistance::new_of`] with the tail length as a
    /// dual number), in place of the model's own.
    pub fn body_rates_with<D: DualScalar>(&self, rr: &ReducedResistance<D>, q: &Matrix3<D>, delta: D, omega: D) -> Result<BodyRates<D>, ModelError> {
        self.body_rates_of(rr, q, delta, omega, &self.inputs())
    }

    /// [`Swimmer::body_rates_with`] with the [`FieldInputs`] `inp` (as dual
    /// scalars) in place of the model's own: derivatives in them come out exactly.
    pub fn body_rates_of<D: DualScalar>(&self, rr: &ReducedResistance<D>, q: &Matrix3<D>, delta: D, omega: D, inp: &FieldInputs<D>) -> Result<BodyRates<D>, ModelError> {
        check_finite("omega", omega.re())?;
        for v in q.iter() {
            check_finite("orientation", v.re())?;
        }
        check_finite("delta", delta.re())?;
        super::error::check_rotation(&q.map(|v| v.re()))?;
        let rhs = self.body_rhs_of(rr, q, delta, omega, inp);
        let x: SVector<D, 4> = solve_rotational(&rr.rotational, &rhs)
            .ok_or(ModelError::Singular { reason: "rotational resistance R' (aligned links with d_t = 0?)" })?;
        let w_rel = Vector3::new(x[0], x[1], x[2]);
        let n = Vector3::new(q[(2, 0)], q[(2, 1)], q[(2, 2)]) * omega;
        let w_lab = w_rel + n;
        let v_body = rr.translation * Vector4::new(w_lab[0], w_lab[1], w_lab[2], x[3]);
        let bad = w_rel.iter().chain(v_body.iter()).chain(std::iter::once(&x[3])).map(|v| v.re()).find(|v| !v.is_finite());
        if let Some(value) = bad {
            return Err(ModelError::OutOfRange {
                quantity: "a body rate",
                value,
                inputs: format!("alpha = {:e}, omega = {:e}, h = {:e}, delta = {:e}", inp.alpha.re(), omega.re(), inp.h.re(), delta.re()),
                hint: "the parameters are too large for double precision",
            });
        }
        Ok(BodyRates { w_rel, delta_dot: x[3], v_body })
    }
}

impl Swimmer {
    /// The body balance `R'(delta) (w_rel, delta') = g(Q, delta, omega)`,
    /// `g = F(Q, delta) - R_rot(delta) (omega n, 0)`, `n = Q^T e_z`, solved at
    /// `(q, delta, omega)` together with its exact derivatives, in `f64`:
    /// `d(w_rel, delta') = R'^{-1} (dg - dR' (w_rel, delta'))` along the
    /// three orientation directions `dq[j]` (`dQ` of a chart coordinate),
    /// `delta` (`R'`, `R_rot` from one `Dual64` pass of the resistance) and
    /// `omega`. Returns `[x, dx_0, dx_1, dx_2, dx_delta, dx_omega]`,
    /// `x = (w_rel, delta')` in `1/t_m`.
    ///
    /// Errors: non-finite inputs, a singular `R'`, and rates that overflow
    /// ([`ModelError::OutOfRange`], as [`Swimmer::body_rates_of`]).
    pub(crate) fn balance_linearization(&self, q: &Matrix3<f64>, dq: &[Matrix3<f64>; 3], delta: f64, omega: f64) -> Result<[Vector4<f64>; 6], ModelError> {
        self.balance_linearization_of(q, dq, delta, omega, &self.inputs()).map(|(out, _)| out)
    }

    /// [`Swimmer::balance_linearization`] generic over the (dual) scalar,
    /// with the [`FieldInputs`] `inp` in place of the model's own (the
    /// resistance's `delta`-derivative from one `Dual<D>` pass); also returns
    /// `R'` for further right-hand sides (the derivatives in `alpha`, `h`,
    /// which enter `g` only). With `D = f64` and the model's own inputs the
    /// values are [`Swimmer::balance_linearization`]'s bit for bit.
    #[allow(clippy::type_complexity)]
    pub(crate) fn balance_linearization_of<D: DualScalar>(
        &self,
        q: &Matrix3<D>,
        dq: &[Matrix3<D>; 3],
        delta: D,
        omega: D,
        inp: &FieldInputs<D>,
    ) -> Result<([Vector4<D>; 6], SMatrix<D, 4, 4>), ModelError> {
        check_finite("omega", omega.re())?;
        check_finite("delta", delta.re())?;
        for v in q.iter() {
            check_finite("orientation", v.re())?;
        }
        let dd = num_dual::Dual::<D>::new(delta, D::one());
        let rr = self.resistance(dd)?;
        let rrot_d = self.rotation_coupling_of(&rr, dd, inp.a3_blend.map(num_dual::Dual::from_re));
        let rp = rr.rotational.map(|v| v.re);
        let rp_d = rr.rotational.map(|v| v.eps);
        let rrot = rrot_d.map(|v| v.re);
        let rrot_dd = rrot_d.map(|v| v.eps);
        let (h, alpha) = (inp.h, inp.alpha);
        let singular = || ModelError::Singular { reason: "rotational resistance R' (aligned links with d_t = 0?)" };
        let solve = |b: &Vector4<D>| solve_rotational(&rp, b).ok_or_else(singular);
        let z = D::zero();
        // g = F(Q, delta) - R_rot (omega n, 0), F = (0, -(Q^T b)_z, (Q^T b)_y, -alpha delta)
        let zrow = |m: &Matrix3<D>| Vector4::new(m[(2, 0)], m[(2, 1)], m[(2, 2)], z);
        let bb = |m: &Matrix3<D>| m.transpose() * Vector3::new(D::one(), z, h);
        let b0 = bb(q);
        let n0 = zrow(q);
        let g = Vector4::new(z, -b0[2], b0[1], -delta * alpha) - rrot * (n0 * omega);
        let xs = solve(&g)?;
        let mut out = [xs; 6];
        for j in 0..3 {
            let db = bb(&dq[j]);
            out[1 + j] = solve(&(Vector4::new(z, -db[2], db[1], z) - rrot * (zrow(&dq[j]) * omega)))?;
        }
        out[4] = solve(&(Vector4::new(z, z, z, -alpha) - rrot_dd * (n0 * omega) - rp_d * xs))?;
        out[5] = solve(&(-(rrot * n0)))?;
        if let Some(value) = out.iter().flat_map(|v| v.iter()).map(|v| v.re()).find(|v| !v.is_finite()) {
            let (alpha, omega, h, delta) = (alpha.re(), omega.re(), h.re(), delta.re());
            return Err(ModelError::OutOfRange {
                quantity: "a body rate",
                value,
                inputs: format!("alpha = {alpha:e}, omega = {omega:e}, h = {h:e}, delta = {delta:e}"),
                hint: "the parameters are too large for double precision",
            });
        }
        Ok((out, rp))
    }
}

/// `R' x = b` using the parity structure of `R'`: block diagonal between
/// `(w_x, w_y)` and `(w_z, delta')` (the off-block entries are exact zeros for
/// the planar body, see [`ReducedResistance::new`]), i.e. two 2x2 solves
/// (Cramer, the blocks are well conditioned symmetric-like resistances);
/// the general pivoted 4x4 elimination otherwise or if a block is singular.
pub(crate) fn solve_rotational<D: DualScalar>(m: &SMatrix<D, 4, 4>, b: &SVector<D, 4>) -> Option<SVector<D, 4>> {
    let z = D::zero();
    let off_zero = [(0, 2), (0, 3), (1, 2), (1, 3), (2, 0), (2, 1), (3, 0), (3, 1)]
        .iter()
        .all(|&(i, j)| m[(i, j)] == z);
    if off_zero {
        let solve2 = |i: usize, j: usize| -> Option<(D, D)> {
            let det = m[(i, i)] * m[(j, j)] - m[(i, j)] * m[(j, i)];
            let scale = (m[(i, i)].re().abs() + m[(i, j)].re().abs()) * (m[(j, i)].re().abs() + m[(j, j)].re().abs());
            if !(det.re().is_finite() && det.re().abs() > 1e-12 * scale) {
                return None;
            }
            let id = det.recip();
            Some(((m[(j, j)] * b[i] - m[(i, j)] * b[j]) * id, (m[(i, i)] * b[j] - m[(j, i)] * b[i]) * id))
        };
        if let (Some((x0, x1)), Some((x2, x3))) = (solve2(0, 1), solve2(2, 3)) {
            return Some(SVector::<D, 4>::new(x0, x1, x2, x3));
        }
    }
    linalg::solve_vec(m, b)
}

pub(crate) fn check_finite(name: &'static str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::NonFiniteState { name, value })
    }
}
