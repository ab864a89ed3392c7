//! The reduced dynamics in a chart that is regular at the gimbal lock.
//!
//! State `x = (u_1, u_2, u_3, delta)` with `Q = Q_0 exp([u]_x)` the head
//! orientation relative to the rotating frame ([`ExpChart`]). The vector field
//! is `u' = J_r^{-1}(u) w_rel`, `delta' = delta'`, with `(w_rel, delta')` from
//! the body-frame balance ([`super::swimmer`]). Nothing here divides by
//! `sin(theta)`: the field is finite and smooth through `theta = pi`, so planar
//! tumbling can be integrated and linearised honestly (`docs/errata.md` item 13).

use super::chart::{so3_exp_and_right_jacobian_inv, so3_exp_and_right_jacobian_inv_derivatives, EulerAngles, ExpChart};
use super::error::ModelError;
use super::resistance::ReducedResistance;
use super::scalar::{c, DualScalar};
use super::swimmer::{check_finite, solve_rotational, FieldInput, FieldInputs, Swimmer};
use super::variant::ModelVariant;
use nalgebra::{Matrix4, Vector3, Vector4};

impl Swimmer {
    /// `x' = f(x)` in exponential coordinates about `chart.base` (units `1/t_m`).
    pub fn regular_field<D: DualScalar>(&self, chart: &ExpChart, x: &Vector4<D>) -> Result<Vector4<D>, ModelError> {
        self.regular_field_at(chart, x, D::from(self.params().omega))
    }

    /// [`Swimmer::regular_field`] at a frequency `omega` given as a (dual)
    /// scalar: the continuation parameter.
    pub fn regular_field_at<D: DualScalar>(&self, chart: &ExpChart, x: &Vector4<D>, omega: D) -> Result<Vector4<D>, ModelError> {
        check_finite("delta", x[3].re())?;
        let rr = self.resistance(x[3])?;
        self.regular_field_with(chart, x, omega, &rr)
    }

    /// [`Swimmer::regular_field_at`] with a given reduced resistance `rr` at
    /// the state's `delta = x[3]` ([`Swimmer::body_rates_with`]).
    pub fn regular_field_with<D: DualScalar>(&self, chart: &ExpChart, x: &Vector4<D>, omega: D, rr: &ReducedResistance<D>) -> Result<Vector4<D>, ModelError> {
        self.regular_field_of(chart, x, omega, rr, &self.inputs())
    }

    /// [`Swimmer::regular_field_with`] with the [`super::swimmer::FieldInputs`]
    /// `inp` (joint stiffness, axial field, `a_3` blend) as (dual) scalars
    /// ([`Swimmer::body_rates_of`]).
    pub fn regular_field_of<D: DualScalar>(&self, chart: &ExpChart, x: &Vector4<D>, omega: D, rr: &ReducedResistance<D>, inp: &super::swimmer::FieldInputs<D>) -> Result<Vector4<D>, ModelError> {
        let u = Vector3::new(x[0], x[1], x[2]);
        // Q = Q_0 exp([u]) and J_r^{-1}(u) share their coefficients.
        let (e, jinv) = so3_exp_and_right_jacobian_inv(&u);
        let q = chart.base.map(c::<D>) * e;
        let r = self.body_rates_of(rr, &q, x[3], omega, inp)?;
        let ud = jinv * r.w_rel;
        Ok(Vector4::new(ud[0], ud[1], ud[2], r.delta_dot))
    }

    /// `f = regular_field_at(chart, x, omega)` with its exact Jacobian
    /// `f_x` and `f_omega`, by the chain rule through the body balance
    /// `R'(delta) (w_rel, delta') = g(Q(u), delta, omega)`:
    ///
    /// * the reduced resistance `R'`, `R_rot` (functions of `delta` only) in
    ///   one `Dual64` pass in `delta`: value and `d/d delta`;
    /// * `Q(u)`, `J_r^{-1}(u)` and their `u_j`-derivatives in closed form
    ///   ([`super::chart`]'s right Jacobian of SO(3));
    /// * then in `f64`: `x = R'^{-1} g`, `dx = R'^{-1} (dg - dR' x)` for each of
    ///   the five directions, `d(J_r^{-1} w) = dJ_r^{-1} w + J_r^{-1} dw`.
    ///
    /// The same derivatives as five `Dual64` sweeps of the field (up to
    /// rounding), without recomputing the resistance in the four directions it
    /// does not depend on. Returns `(f, f_x, f_omega)`.
    #[allow(clippy::type_complexity)]
    pub fn regular_linearization(
        &self,
        chart: &ExpChart,
        x: &Vector4<f64>,
        omega: f64,
    ) -> Result<(Vector4<f64>, Matrix4<f64>, Vector4<f64>), ModelError> {
        self.regular_linearization_of(chart, x, omega, &self.inputs(), None).map(|(f, fx, fp, _)| (f, fx, fp))
    }

    /// [`Swimmer::regular_linearization`] generic over the (dual) scalar,
    /// with the [`FieldInputs`] `inp` in place of the model's own, and the
    /// derivative `f_q` in one input `q` ([`FieldInput`]; zero for `None`):
    /// `(f, f_x, f_omega, f_q)`. With `D = f64`, the model's own inputs and
    /// `None` the values are [`Swimmer::regular_linearization`]'s bit for bit.
    ///
    /// One `Dual64` pass of it with `x = x_0 + ε v` gives, in its `ε`
    /// parts, `d/dε [f_x, f_omega, f_q](x_0 + ε v)`: by the symmetry of
    /// second derivatives the columns `(f_x)_ζ v` for every unknown `ζ`
    /// (what the augmented systems of two-parameter continuation need).
    #[allow(clippy::type_complexity)]
    pub fn regular_linearization_of<D: DualScalar>(
        &self,
        chart: &ExpChart,
        x: &Vector4<D>,
        omega: D,
        inp: &FieldInputs<D>,
        input: Option<FieldInput>,
    ) -> Result<(Vector4<D>, Matrix4<D>, Vector4<D>, Vector4<D>), ModelError> {
        for v in x.iter().take(3) {
            check_finite("orientation", v.re())?;
        }
        // orientation: value and u-derivatives (closed forms)
        let (e, jinv, de, djinv) = so3_exp_and_right_jacobian_inv_derivatives(&Vector3::new(x[0], x[1], x[2]));
        let base = chart.base.map(c::<D>);
        let q = base * e;
        let dq = de.map(|m| base * m);
        let (dx, rp) = self.balance_linearization_of(&q, &dq, x[3], omega, inp)?;
        let w = dx[0].xyz();
        let column = |dx: &Vector4<D>, extra: Vector3<D>| {
            let d = jinv * dx.xyz() + extra;
            Vector4::new(d[0], d[1], d[2], dx[3])
        };
        let f = column(&dx[0], Vector3::zeros());
        let mut fx = Matrix4::<D>::zeros();
        for j in 0..3 {
            fx.set_column(j, &column(&dx[1 + j], djinv[j] * w));
        }
        fx.set_column(3, &column(&dx[4], Vector3::zeros()));
        let fp = column(&dx[5], Vector3::zeros());
        let z = D::zero();
        // g is linear in alpha (-alpha delta) and h (b_rot = (1, 0, h)); R' depends on neither
        let dg = match input {
            None => None,
            Some(FieldInput::Alpha) => Some(Vector4::new(z, z, z, -x[3])),
            Some(FieldInput::H) => Some(Vector4::new(z, -q[(2, 2)], q[(2, 1)], z)),
            // g = F - R_rot (omega n, 0): d R_rot / dt is R''s w_z column (rows
            // w_z, delta') times a_3^printed / a_3^fp - 1
            Some(FieldInput::A3Blend) => {
                let k = (ModelVariant::PaperPrinted.rotation_scale(x[3]) - D::one()) * omega * q[(2, 2)];
                Some(Vector4::new(z, z, -rp[(2, 2)] * k, -rp[(3, 2)] * k))
            }
        };
        let fq = match dg {
            None => Vector4::zeros(),
            Some(dg) => {
                let dxq = solve_rotational(&rp, &dg).ok_or(ModelError::Singular { reason: "rotational resistance R' (aligned links with d_t = 0?)" })?;
                column(&dxq, Vector3::zeros())
            }
        };
        Ok((f, fx, fp, fq))
    }

    /// Head-centre velocity (rotating-frame components, `l_1/t_m`) at a
    /// regular-chart state.
    pub fn regular_head_velocity<D: DualScalar>(&self, chart: &ExpChart, x: &Vector4<D>) -> Result<Vector3<D>, ModelError> {
        let q = chart.rotation(&Vector3::new(x[0], x[1], x[2]));
        let r = self.body_rates(&q, x[3])?;
        Ok(q * r.v_body)
    }
}

/// Regular-chart coordinates of an Euler-chart state `(beta, theta, psi, delta)`.
pub fn euler_to_regular(chart: &ExpChart, qa: &Vector4<f64>) -> Vector4<f64> {
    let q = super::chart::euler_zxz(qa[0], qa[1], qa[2]);
    let u = chart.coordinates(&q);
    Vector4::new(u[0], u[1], u[2], qa[3])
}

/// Euler angles (and `delta`) of a regular-chart state; at the gimbal lock
/// the returned [`EulerAngles`] says so.
pub fn regular_to_euler(chart: &ExpChart, x: &Vector4<f64>) -> (EulerAngles, f64) {
    let q = chart.rotation(&Vector3::new(x[0], x[1], x[2]));
    (EulerAngles::from_rotation(&q), x[3])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::scalar::seeded;
    use crate::model::{ModelVariant, Params};

    /// The chain-rule linearisation equals five `Dual64` sweeps of the field.
    #[test]
    fn regular_linearization_matches_dual_sweeps() {
        let charts = [ExpChart::planar(), ExpChart::new(super::super::chart::euler_zxz(0.3, 1.1, -0.4))];
        for variant in ModelVariant::ALL {
            for alpha in [0.2, 1.0, 3.0] {
                let sw = Swimmer::new(Params::paper_simplified(alpha, 0.7).unwrap(), variant).unwrap();
                for chart in &charts {
                    for (x, om) in [
                        (Vector4::new(0.1, -0.2, 0.3, 0.4), 0.7),
                        (Vector4::new(0.0, 0.0, 0.0, 0.05), 2.0),
                        (Vector4::new(1e-9, 2e-9, -1e-9, -1.3), 15.0),
                        (Vector4::new(1.2, -0.5, 0.6, 2.5), 0.05),
                    ] {
                        let (f, fx, fp) = sw.regular_linearization(chart, &x, om).unwrap();
                        let f0 = sw.regular_field_at(chart, &x, om).unwrap();
                        assert!((f - f0).amax() <= 1e-14 * f0.amax().max(1.0), "f {f} vs {f0}");
                        let scale = fx.amax().max(fp.amax()).max(1.0);
                        for j in 0..5 {
                            let (xd, od) = seeded(&x, om, j);
                            let col = sw.regular_field_at(chart, &xd, od).unwrap().map(|d| d.eps);
                            let ours = if j < 4 { fx.column(j).into_owned() } else { fp };
                            assert!((ours - col).amax() <= 1e-12 * scale, "{variant:?} alpha {alpha} x {x} column {j}: {ours} vs {col}");
                        }
                    }
                }
            }
        }
        let sw = Swimmer::new(Params::paper_simplified(1.0, 0.7).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        assert!(sw.regular_linearization(&charts[0], &Vector4::new(f64::NAN, 0.0, 0.0, 0.0), 1.0).is_err());
        assert!(sw.regular_linearization(&charts[0], &Vector4::zeros(), f64::INFINITY).is_err());
    }
}
