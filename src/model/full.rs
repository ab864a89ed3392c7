//! The full 7-DOF lab-frame model `A(q) q' = b(q, t)`,
//! `q = (x, y, z, phi, theta, psi, delta)`.
//!
//! With `R_1 = R_z(phi) R_x(theta) R_z(psi)` the head orientation, the body
//! generalised velocity is `xi = (R_1^T (x', y', z'), E(theta, psi) (phi', theta', psi'), delta')`
//! and force, torque and joint-moment balance read `R(delta) xi = F`, so
//! `A(q) = R(delta) diag(R_1^T, E(theta, psi), 1)` and
//! `b(q, t) = (0, t_1 x R_1^T B(t), -alpha delta)` with the field
//! `B(t) = (cos(omega t), sin(omega t), h)` (counter-clockwise about `+z` for
//! `omega > 0`; `docs/errata.md` item 1). Units: lengths `l_1`, time `t_m`, torques `b m`.
//! Rows are body-frame force (3), torque about the head centre (3), joint moment (1).

use super::chart::{euler_rate_matrix, euler_zxz};
use super::error::ModelError;
use super::linalg;
use super::resistance::articulated_resistance;
use super::scalar::{c, DualScalar};
use super::swimmer::{check_finite, Swimmer};
use nalgebra::{SMatrix, SVector, Vector3};

impl Swimmer {
    /// The field `B(t) / b = (cos(omega t), sin(omega t), h)`.
    pub fn field<D: DualScalar>(&self, t: D) -> Vector3<D> {
        let (s, co) = (t * c::<D>(self.params().omega)).sin_cos();
        Vector3::new(co, s, c::<D>(self.params().h))
    }

    /// `A(q)` (7x7).
    pub fn full_matrix<D: DualScalar>(&self, q: &SVector<D, 7>) -> SMatrix<D, 7, 7> {
        let r = articulated_resistance(&self.params().drag, self.params().eta, q[6]);
        let r1 = euler_zxz(q[3], q[4], q[5]);
        let e = euler_rate_matrix(q[4], q[5]);
        let mut k = SMatrix::<D, 7, 7>::zeros();
        k.fixed_view_mut::<3, 3>(0, 0).copy_from(&r1.transpose());
        k.fixed_view_mut::<3, 3>(3, 3).copy_from(&e);
        k[(6, 6)] = D::one();
        r * k
    }

    /// `b(q, t)` (7).
    pub fn full_rhs<D: DualScalar>(&self, q: &SVector<D, 7>, t: D) -> SVector<D, 7> {
        let r1 = euler_zxz(q[3], q[4], q[5]);
        let bb = r1.transpose() * self.field(t);
        let mut b = SVector::<D, 7>::zeros();
        b[4] = -bb[2];
        b[5] = bb[1];
        b[6] = -q[6] * c::<D>(self.params().alpha);
        b
    }

    /// `q' = A(q)^{-1} b(q, t)`; fails at the gimbal lock or on non-finite input.
    pub fn full_rates<D: DualScalar>(&self, q: &SVector<D, 7>, t: D) -> Result<SVector<D, 7>, ModelError> {
        const NAMES: [&str; 7] = ["x", "y", "z", "phi", "theta", "psi", "delta"];
        for (i, v) in q.iter().enumerate() {
            check_finite(NAMES[i], v.re())?;
        }
        check_finite("t", t.re())?;
        if q[4].sin().re().abs() < super::reduced::GIMBAL_LOCK_TOLERANCE {
            return Err(ModelError::Singular { reason: "ZXZ Euler chart at sin(theta) = 0" });
        }
        linalg::solve_vec(&self.full_matrix(q), &self.full_rhs(q, t))
            .ok_or(ModelError::Singular { reason: "A(q)" })
    }
}
