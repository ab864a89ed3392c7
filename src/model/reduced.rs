//! The reduced 4-DOF system in the ZXZ Euler chart,
//! `A'(q_a) q_a' = g(q_a)`, `q_a = (beta, theta, psi, delta)`.
//!
//! `A'(q_a) = A_aa - A_ad A_dd^{-1} A_da = R'(delta) diag(E(theta, psi), 1)` with
//! columns `(beta', theta', psi', delta')` and rows (x', y', z' torque about the
//! head centre, tail moment about the joint), and
//! `g(q_a) = F(Q, delta) - R_rot(delta) (omega n, 0)` (see [`super::swimmer`]),
//! all in units of `b m` and `t_m`. `det A' = -det R' sin(theta)`: the chart is
//! singular at the gimbal lock `sin(theta) = 0`; there use
//! [`super::regular`].

use super::chart::{euler_rate_matrix, euler_zxz};
use super::error::ModelError;
use super::scalar::DualScalar;
use super::swimmer::{check_finite, Swimmer};
use nalgebra::{Matrix4, Vector3, Vector4};

/// Below this `|sin theta|` the Euler-chart vector field refuses to evaluate.
pub const GIMBAL_LOCK_TOLERANCE: f64 = 1e-10;

fn check_state<D: DualScalar>(qa: &Vector4<D>) -> Result<(), ModelError> {
    const NAMES: [&str; 4] = ["beta", "theta", "psi", "delta"];
    for (i, v) in qa.iter().enumerate() {
        check_finite(NAMES[i], v.re())?;
    }
    Ok(())
}

impl Swimmer {
    /// `A'(q_a)`, columns `(beta', theta', psi', delta')`.
    pub fn euler_a_prime<D: DualScalar>(&self, qa: &Vector4<D>) -> Result<Matrix4<D>, ModelError> {
        check_state(qa)?;
        let rr = self.resistance(qa[3])?;
        let e = euler_rate_matrix(qa[1], qa[2]);
        let mut blk = Matrix4::<D>::zeros();
        blk.fixed_view_mut::<3, 3>(0, 0).copy_from(&e);
        blk[(3, 3)] = D::one();
        Ok(rr.rotational * blk)
    }

    /// `g(q_a)`, rows as [`Swimmer::euler_a_prime`].
    pub fn euler_g<D: DualScalar>(&self, qa: &Vector4<D>) -> Result<Vector4<D>, ModelError> {
        check_state(qa)?;
        let rr = self.resistance(qa[3])?;
        let q = euler_zxz(qa[0], qa[1], qa[2]);
        Ok(self.body_rhs(&rr, &q, qa[3]))
    }

    /// The vector field `q_a' = A'^{-1} g` in units of `1/t_m`. Fails with
    /// [`ModelError::Singular`] at the gimbal lock `|sin theta| < 1e-10`.
    pub fn euler_field<D: DualScalar>(&self, qa: &Vector4<D>) -> Result<Vector4<D>, ModelError> {
        check_state(qa)?;
        let (st, ct) = qa[1].sin_cos();
        if st.re().abs() < GIMBAL_LOCK_TOLERANCE {
            return Err(ModelError::Singular { reason: "ZXZ Euler chart at sin(theta) = 0 (use the regular chart)" });
        }
        let q = euler_zxz(qa[0], qa[1], qa[2]);
        let r = self.body_rates(&q, qa[3])?;
        let (sp, cp) = qa[2].sin_cos();
        let w = r.w_rel;
        let beta_dot = (w[0] * sp + w[1] * cp) / st;
        let theta_dot = w[0] * cp - w[1] * sp;
        let psi_dot = w[2] - beta_dot * ct;
        Ok(Vector4::new(beta_dot, theta_dot, psi_dot, r.delta_dot))
    }

    /// Head-centre velocity in rotating-frame components (units `l_1/t_m`);
    /// its `z` component is the lab-frame `V_z`. Regular at the gimbal lock.
    pub fn euler_head_velocity<D: DualScalar>(&self, qa: &Vector4<D>) -> Result<Vector3<D>, ModelError> {
        check_state(qa)?;
        let q = euler_zxz(qa[0], qa[1], qa[2]);
        let r = self.body_rates(&q, qa[3])?;
        Ok(q * r.v_body)
    }
}
