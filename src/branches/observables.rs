//! Swimming observables at a synchronous state.
//!
//! At a relative equilibrium (`q_a' = 0`) the head turns with the field,
//! `w = omega n`, `n = Q^T e_z`, and the head-centre velocity is
//! `v = Q T(delta) (omega n, 0)` (rotating-frame components, units `l_1/t_m`,
//! `T` from [`crate::model::ReducedResistance`]). Its `z` component is the lab
//! swimming speed `t_m V_z / l_1 = n . T(delta) (omega n, 0)`; this equals
//! `Swimmer::euler_head_velocity(q_a)[2]` at an equilibrium (tested), and is
//! written out here so that it can be differentiated with dual numbers in
//! `delta` *and* `omega`.
//!
//! * pitch `Delta z / l_1 = 2 pi V_z / omega` (displacement per field turn);
//! * cone angles `gamma_1 = acos(t_1 . e_z) = acos(S_t S_p)`,
//!   `gamma_2 = acos(t_2 . e_z) = acos(S_t sin(psi + delta))`: angles between
//!   head / tail axis and `z` (rad; `pi/2` for planar tumbling).

use super::error::BranchError;
use crate::model::chart::euler_zxz;
use crate::model::{DualScalar, Swimmer};
use nalgebra::{Vector3, Vector4};

/// Observables of one synchronous state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observables {
    /// `t_m V_z / l_1`.
    pub vz: f64,
    /// `Delta z / l_1 = 2 pi V_z / omega`.
    pub pitch: f64,
    /// `gamma_1` (rad).
    pub gamma1: f64,
    /// `gamma_2` (rad).
    pub gamma2: f64,
}

/// `t_m V_z / l_1 = n . T(delta) (omega n, 0)` at an equilibrium state
/// `q_a = (beta, theta, psi, delta)` and frequency `omega` (generic; the
/// swimmer's own `omega` is ignored).
pub fn equilibrium_vz<D: DualScalar>(sw: &Swimmer, qa: &Vector4<D>, omega: D) -> Result<D, BranchError> {
    let rr = sw.resistance(qa[3])?;
    let q = euler_zxz(qa[0], qa[1], qa[2]);
    let n = Vector3::new(q[(2, 0)], q[(2, 1)], q[(2, 2)]);
    let v = rr.translation * Vector4::new(n[0] * omega, n[1] * omega, n[2] * omega, D::zero());
    Ok(n.dot(&v))
}

/// All observables at an equilibrium state `q_a` and frequency `omega`.
pub fn observables(sw: &Swimmer, qa: &Vector4<f64>, omega: f64) -> Result<Observables, BranchError> {
    let vz = equilibrium_vz(sw, qa, omega)?;
    let q = euler_zxz(qa[0], qa[1], qa[2]);
    let (sd, cd) = qa[3].sin_cos();
    let z1 = q[(2, 0)].clamp(-1.0, 1.0);
    let z2 = (q[(2, 0)] * cd + q[(2, 1)] * sd).clamp(-1.0, 1.0);
    Ok(Observables { vz, pitch: 2.0 * std::f64::consts::PI * vz / omega, gamma1: z1.acos(), gamma2: z2.acos() })
}
