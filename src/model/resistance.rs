//! Resistance of the articulated two-link body, from the per-link resistance
//! matrices and the joint kinematics (first principles).
//!
//! Everything is written in the head's body frame `{x', y', z'}` (head axis
//! `t_1 = x'`, joint axis `z'`), with the head centre as reference point.
//! The generalised velocity is `xi = (v, w, delta')`: `v` the head-centre
//! velocity, `w` the head angular velocity (both in body components), and the
//! joint rate. The tail axis is `t_2 = (cos delta, sin delta, 0)`; the joint
//! sits at the head's `+t_1` end, `r_J = (1/2) t_1`, and the tail centre at
//! `r_2 = (1/2) t_1 + (eta/2) t_2` (lengths in units of `l_1`).
//!
//! Link kinematics `(v_i, w_i) = J_i xi`:
//! `v_1 = v`, `w_1 = w`;
//! `v_2 = v + w x r_2 + delta' z' x (eta/2) t_2`, `w_2 = w + delta' z'`.
//! By virtual power the generalised drag is `Q = -R(delta) xi` with
//! `R = sum_i J_i^T K_i J_i`, `K_i = diag(C_i, D_i)`,
//! `C_i = c_n I + (c_t - c_n) t_i t_i^T`, `D_i = d_n I + (d_t - d_n) t_i t_i^T`.
//! The rows of `R xi` are: total force (3), total torque about the head centre
//! (3), and the tail's moment about the joint axis (1).

use super::linalg;
use super::params::{DragCoefficients, LinkDrag};
use super::scalar::{c, DualScalar};
use nalgebra::{SMatrix, Vector3};

fn link_matrix<D: DualScalar>(t: &Vector3<D>, along: f64, normal: f64) -> SMatrix<D, 3, 3> {
    let mut m = t * t.transpose() * c::<D>(along - normal);
    for i in 0..3 {
        m[(i, i)] += c::<D>(normal);
    }
    m
}

fn cross_matrix<D: DualScalar>(r: &Vector3<D>) -> SMatrix<D, 3, 3> {
    let z = D::zero();
    SMatrix::<D, 3, 3>::new(z, -r[2], r[1], r[2], z, -r[0], -r[1], r[0], z)
}

fn add_link<D: DualScalar>(
    r: &mut SMatrix<D, 7, 7>,
    j: &SMatrix<D, 6, 7>,
    t: &Vector3<D>,
    drag: &LinkDrag,
    scale: f64,
) {
    let ct = link_matrix(t, drag.c_t, drag.c_n);
    let dr = link_matrix(t, drag.d_t, drag.d_n);
    let mut k = SMatrix::<D, 6, 6>::zeros();
    k.fixed_view_mut::<3, 3>(0, 0).copy_from(&ct);
    k.fixed_view_mut::<3, 3>(3, 3).copy_from(&dr);
    *r += j.transpose() * k * j * c::<D>(scale);
}

/// The 7x7 generalised resistance matrix `R(delta)` of the articulated body
/// (see the module documentation), in units of `c_t^1` (forces),
/// `c_t^1 l_1` (force per angular rate, torque per velocity) and `c_t^1 l_1^2`.
pub fn articulated_resistance<D: DualScalar>(
    drag: &DragCoefficients,
    eta: f64,
    delta: D,
) -> SMatrix<D, 7, 7> {
    let (s, co) = delta.sin_cos();
    let zero = D::zero();
    let one = D::one();
    let t1 = Vector3::new(one, zero, zero);
    let t2 = Vector3::new(co, s, zero);
    let half = c::<D>(0.5);
    let r2 = t1 * half + t2 * c::<D>(eta * 0.5);
    let mut r = SMatrix::<D, 7, 7>::zeros();

    let mut j1 = SMatrix::<D, 6, 7>::zeros();
    for i in 0..6 {
        j1[(i, i)] = one;
    }
    add_link(&mut r, &j1, &t1, &drag.head, 1.0);

    let mut j2 = SMatrix::<D, 6, 7>::zeros();
    for i in 0..3 {
        j2[(i, i)] = one;
        j2[(3 + i, 3 + i)] = one;
    }
    let neg_r2x = -cross_matrix(&r2);
    j2.fixed_view_mut::<3, 3>(0, 3).copy_from(&neg_r2x);
    let dv = Vector3::new(-s, co, zero) * c::<D>(eta * 0.5); // z' x (eta/2) t_2
    j2[(0, 6)] = dv[0];
    j2[(1, 6)] = dv[1];
    j2[(2, 6)] = dv[2];
    j2[(5, 6)] = one;
    add_link(&mut r, &j2, &t2, &drag.tail, 1.0);
    r
}

/// The articulated resistance with the translational velocity eliminated by
/// force balance (Stokes flow: no net force).
#[derive(Debug, Clone, Copy)]
pub struct ReducedResistance<D: DualScalar> {
    /// `R'(delta) = R_aa - R_av R_vv^{-1} R_va` (4x4), acting on
    /// `(w_x', w_y', w_z', delta')` and giving (torque about the head centre,
    /// joint moment).
    pub rotational: SMatrix<D, 4, 4>,
    /// `T(delta) = -R_vv^{-1} R_va` (3x4): the head-centre velocity in body
    /// components, `v = T (w, delta')`.
    pub translation: SMatrix<D, 3, 4>,
}

impl<D: DualScalar> ReducedResistance<D> {
    /// Eliminate the translation from [`articulated_resistance`]. Returns
    /// `None` if `R_vv` is singular (it never is for positive `c_t`, `c_n`).
    pub fn new(drag: &DragCoefficients, eta: f64, delta: D) -> Option<Self> {
        Self::from_full(&articulated_resistance(drag, eta, delta))
    }

    /// The Schur complement of a given 7x7 resistance.
    pub fn from_full(r: &SMatrix<D, 7, 7>) -> Option<Self> {
        let rvv: SMatrix<D, 3, 3> = r.fixed_view::<3, 3>(0, 0).into_owned();
        let rva: SMatrix<D, 3, 4> = r.fixed_view::<3, 4>(0, 3).into_owned();
        let rav: SMatrix<D, 4, 3> = r.fixed_view::<4, 3>(3, 0).into_owned();
        let raa: SMatrix<D, 4, 4> = r.fixed_view::<4, 4>(3, 3).into_owned();
        let x = linalg::solve(&rvv, &rva)?;
        let translation = -x;
        let rotational = raa + rav * translation;
        Some(ReducedResistance { rotational, translation })
    }
}
