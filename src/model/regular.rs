//! The reduced dynamics in a chart that is regular at the gimbal lock.
//!
//! State `x = (u_1, u_2, u_3, delta)` with `Q = Q_0 exp([u]_x)` the head
//! orientation relative to the rotating frame ([`ExpChart`]). The vector field
//! is `u' = J_r^{-1}(u) w_rel`, `delta' = delta'`, with `(w_rel, delta')` from
//! the body-frame balance ([`super::swimmer`]). Nothing here divides by
//! `sin(theta)`: the field is finite and smooth through `theta = pi`, so planar
//! tumbling can be integrated and linearised honestly (ERRATA item 13).

use super::chart::{so3_right_jacobian_inv, EulerAngles, ExpChart};
use super::error::ModelError;
use super::scalar::DualScalar;
use super::swimmer::Swimmer;
use nalgebra::{Vector3, Vector4};

impl Swimmer {
    /// `x' = f(x)` in exponential coordinates about `chart.base` (units `1/t_m`).
    pub fn regular_field<D: DualScalar>(&self, chart: &ExpChart, x: &Vector4<D>) -> Result<Vector4<D>, ModelError> {
        self.regular_field_at(chart, x, D::from(self.params().omega))
    }

    /// [`Swimmer::regular_field`] at a frequency `omega` given as a (dual)
    /// scalar: the continuation parameter.
    pub fn regular_field_at<D: DualScalar>(&self, chart: &ExpChart, x: &Vector4<D>, omega: D) -> Result<Vector4<D>, ModelError> {
        let u = Vector3::new(x[0], x[1], x[2]);
        let q = chart.rotation(&u);
        let r = self.body_rates_at(&q, x[3], omega)?;
        let ud = so3_right_jacobian_inv(&u) * r.w_rel;
        Ok(Vector4::new(ud[0], ud[1], ud[2], r.delta_dot))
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
