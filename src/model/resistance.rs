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

fn link_matrix<D: DualScalar>(t: &Vector3<D>, along: D, normal: D) -> SMatrix<D, 3, 3> {
    let mut m = t * t.transpose() * (along - normal);
    for i in 0..3 {
        m[(i, i)] += normal;
    }
    m
}

/// The resistance coefficients of one link ([`LinkDrag`]) in a (dual)
/// scalar, so that derivatives with respect to a link's length or drag come
/// out exactly from dual numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkDragOf<D: DualScalar> {
    /// Translational drag along the axis.
    pub c_t: D,
    /// Translational drag normal to the axis.
    pub c_n: D,
    /// Rotational drag about the axis.
    pub d_t: D,
    /// Rotational drag about a normal.
    pub d_n: D,
}

impl<D: DualScalar> LinkDragOf<D> {
    /// The coefficients of `d` as constants.
    pub fn constant(d: &LinkDrag) -> Self {
        LinkDragOf { c_t: c::<D>(d.c_t), c_n: c::<D>(d.c_n), d_t: c::<D>(d.d_t), d_n: c::<D>(d.d_n) }
    }

    /// [`LinkDrag::slender`] in the scalar `D`: `c_n = 2 c_t`, `d_t = 0`, `d_n = c_n l^2 / 12`.
    pub fn slender(c_t: D, l: D) -> Self {
        let c_n = c_t * c::<D>(2.0);
        LinkDragOf { c_t, c_n, d_t: D::zero(), d_n: c_n * l * l / c::<D>(12.0) }
    }
}

fn cross_matrix<D: DualScalar>(r: &Vector3<D>) -> SMatrix<D, 3, 3> {
    let z = D::zero();
    SMatrix::<D, 3, 3>::new(z, -r[2], r[1], r[2], z, -r[0], -r[1], r[0], z)
}

fn add_block<D: DualScalar, const R: usize, const C: usize>(r: &mut SMatrix<D, 7, 7>, i0: usize, j0: usize, m: &SMatrix<D, R, C>) {
    for j in 0..C {
        for i in 0..R {
            r[(i0 + i, j0 + j)] += m[(i, j)];
        }
    }
}

/// The 7x7 generalised resistance matrix `R(delta)` of the articulated body
/// (see the module documentation), in units of `c_t^1` (forces),
/// `c_t^1 l_1` (force per angular rate, torque per velocity) and `c_t^1 l_1^2`.
///
/// `R = sum_i J_i^T K_i J_i` is assembled block by block (3x3 blocks of
/// `v`, `w` and the joint column) rather than by dense 7x6x6x7 products:
/// with `J_1 = [I_6 | 0]` the head adds `C_1`, `D_1` on the diagonal, and with
/// `J_2 = [[I, A, d_v], [0, I, z']]`, `A = -[r_2]_x`, the tail adds
/// `C_2`, `C_2 A`, `C_2 d_v`, `A^T C_2 A + D_2`, `A^T C_2 d_v + D_2 z'`,
/// `d_v . C_2 d_v + (D_2)_zz` and their transposes.
pub fn articulated_resistance<D: DualScalar>(
    drag: &DragCoefficients,
    eta: f64,
    delta: D,
) -> SMatrix<D, 7, 7> {
    articulated_resistance_of(&LinkDragOf::constant(&drag.head), &LinkDragOf::constant(&drag.tail), c::<D>(eta), delta)
}

/// [`articulated_resistance`] with the link coefficients and the tail length
/// `eta` in the scalar `D` (the same arithmetic), so that `eta` and the drag
/// can be dual-number parameters.
pub fn articulated_resistance_of<D: DualScalar>(head: &LinkDragOf<D>, tail: &LinkDragOf<D>, eta: D, delta: D) -> SMatrix<D, 7, 7> {
    let (s, co) = delta.sin_cos();
    let zero = D::zero();
    let one = D::one();
    let t1 = Vector3::new(one, zero, zero);
    let t2 = Vector3::new(co, s, zero);
    let half = c::<D>(0.5);
    let half_eta = eta * half;
    let r2 = t1 * half + t2 * half_eta;
    let mut r = SMatrix::<D, 7, 7>::zeros();

    // head: J_1 = [I_6 | 0]
    let c1 = link_matrix(&t1, head.c_t, head.c_n);
    let d1 = link_matrix(&t1, head.d_t, head.d_n);
    add_block(&mut r, 0, 0, &c1);
    add_block(&mut r, 3, 3, &d1);

    // tail: v_2 = v + A w + d_v delta', w_2 = w + z' delta'
    let c2 = link_matrix(&t2, tail.c_t, tail.c_n);
    let d2 = link_matrix(&t2, tail.d_t, tail.d_n);
    let a = -cross_matrix(&r2);
    let dv = Vector3::new(-s, co, zero) * half_eta; // z' x (eta/2) t_2
    let c2a = c2 * a;
    let c2dv = c2 * dv;
    let at = a.transpose();
    let ww = at * c2a + d2;
    let wd = at * c2dv + d2.column(2);
    let dd = dv.dot(&c2dv) + d2[(2, 2)];
    add_block(&mut r, 0, 0, &c2);
    add_block(&mut r, 0, 3, &c2a);
    add_block(&mut r, 3, 0, &c2a.transpose());
    add_block(&mut r, 0, 6, &c2dv);
    add_block(&mut r, 6, 0, &c2dv.transpose());
    add_block(&mut r, 3, 3, &ww);
    add_block(&mut r, 3, 6, &wd);
    add_block(&mut r, 6, 3, &wd.transpose());
    r[(6, 6)] += dd;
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
    ///
    /// Uses the parity structure of the planar body (both link axes in the
    /// `x'y'` plane): `R` is block diagonal between `{v_x, v_y, w_z, delta'}`
    /// and `{v_z, w_x, w_y}` (the off-block entries are exact zeros), so
    /// `R_vv^{-1}` splits into a 2x2 and a 1x1 inverse and only the non-zero
    /// blocks of `T` and `R'` are formed. Same result as
    /// [`ReducedResistance::from_full`] up to rounding.
    pub fn new(drag: &DragCoefficients, eta: f64, delta: D) -> Option<Self> {
        Self::reduce(&articulated_resistance(drag, eta, delta))
    }

    /// [`ReducedResistance::new`] with the link coefficients and `eta` in the
    /// scalar `D` ([`articulated_resistance_of`]).
    pub fn new_of(head: &LinkDragOf<D>, tail: &LinkDragOf<D>, eta: D, delta: D) -> Option<Self> {
        Self::reduce(&articulated_resistance_of(head, tail, eta, delta))
    }

    /// The reduction of a planar-body resistance `r` (parity-split Schur
    /// complement, [`ReducedResistance::from_full`] where a block is singular).
    fn reduce(r: &SMatrix<D, 7, 7>) -> Option<Self> {
        let r = *r;
        // in-plane block: v = (v_x, v_y) [rows 0, 1], a = (w_z, delta') [cols 5, 6]
        let (a11, a12, a21, a22) = (r[(0, 0)], r[(0, 1)], r[(1, 0)], r[(1, 1)]);
        let det = a11 * a22 - a12 * a21;
        let rzz = r[(2, 2)];
        if det.re() == 0.0 || !det.re().is_finite() || rzz.re() == 0.0 || !rzz.re().is_finite() {
            return Self::from_full(&r);
        }
        let idet = det.recip();
        let mut translation = SMatrix::<D, 3, 4>::zeros();
        for (k, col) in [(2usize, 5usize), (3, 6)] {
            let (b1, b2) = (r[(0, col)], r[(1, col)]);
            translation[(0, k)] = -(a22 * b1 - a12 * b2) * idet;
            translation[(1, k)] = -(a11 * b2 - a21 * b1) * idet;
        }
        // out-of-plane block: v_z [row 2], (w_x, w_y) [cols 3, 4]
        let irzz = rzz.recip();
        for (k, col) in [(0usize, 3usize), (1, 4)] {
            translation[(2, k)] = -r[(2, col)] * irzz;
        }
        let mut rotational: SMatrix<D, 4, 4> = r.fixed_view::<4, 4>(3, 3).into_owned();
        // R' = R_aa + R_av T, R_av = rows 3..7, cols 0..3; the structural
        // zeros of T (in-plane v from (w_x, w_y), v_z from (w_z, delta')) are
        // skipped by position: a value test would skip an entry whose real
        // part vanishes (e.g. T_zx at delta = 0) and lose its derivative parts
        for i in 0..4 {
            for k in 0..4 {
                let mut acc = rotational[(i, k)];
                for j in 0..3 {
                    if (j < 2) != (k < 2) {
                        acc += r[(3 + i, j)] * translation[(j, k)];
                    }
                }
                rotational[(i, k)] = acc;
            }
        }
        Some(ReducedResistance { rotational, translation })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::LinkDrag;

    /// The dense reference `R = sum_i J_i^T K_i J_i`.
    fn dense(drag: &DragCoefficients, eta: f64, delta: f64) -> SMatrix<f64, 7, 7> {
        fn add_link(r: &mut SMatrix<f64, 7, 7>, j: &SMatrix<f64, 6, 7>, t: &Vector3<f64>, d: &LinkDrag) {
            let mut k = SMatrix::<f64, 6, 6>::zeros();
            k.fixed_view_mut::<3, 3>(0, 0).copy_from(&link_matrix(t, d.c_t, d.c_n));
            k.fixed_view_mut::<3, 3>(3, 3).copy_from(&link_matrix(t, d.d_t, d.d_n));
            *r += j.transpose() * k * j;
        }
        let (s, co) = delta.sin_cos();
        let t1 = Vector3::new(1.0, 0.0, 0.0);
        let t2 = Vector3::new(co, s, 0.0);
        let r2 = t1 * 0.5 + t2 * (eta * 0.5);
        let mut r = SMatrix::<f64, 7, 7>::zeros();
        let mut j1 = SMatrix::<f64, 6, 7>::zeros();
        for i in 0..6 {
            j1[(i, i)] = 1.0;
        }
        add_link(&mut r, &j1, &t1, &drag.head);
        let mut j2 = SMatrix::<f64, 6, 7>::zeros();
        for i in 0..3 {
            j2[(i, i)] = 1.0;
            j2[(3 + i, 3 + i)] = 1.0;
        }
        j2.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-cross_matrix(&r2)));
        let dv = Vector3::new(-s, co, 0.0) * (eta * 0.5);
        for i in 0..3 {
            j2[(i, 6)] = dv[i];
        }
        j2[(5, 6)] = 1.0;
        add_link(&mut r, &j2, &t2, &drag.tail);
        r
    }

    #[test]
    fn parity_reduction_matches_schur_complement() {
        let p = crate::model::Params::paper_simplified(1.0, 0.1).unwrap();
        for eta in [0.5, 1.0, 2.3] {
            for delta in [-2.5f64, -0.3, 0.0, 0.1, 1.0, 3.0] {
                let a = ReducedResistance::new(&p.drag, eta, delta).unwrap();
                let b = ReducedResistance::from_full(&articulated_resistance(&p.drag, eta, delta)).unwrap();
                assert!((a.rotational - b.rotational).amax() <= 1e-14 * b.rotational.amax(), "{eta} {delta}");
                assert!((a.translation - b.translation).amax() <= 1e-14 * b.translation.amax().max(1.0), "{eta} {delta}");
            }
        }
    }

    #[test]
    fn block_assembly_matches_dense_products() {
        let p = crate::model::Params::paper_simplified(1.0, 0.1).unwrap();
        for eta in [0.5, 1.0, 2.3] {
            for delta in [-2.5, -0.3, 0.0, 0.1, 1.0, 3.0] {
                let a = articulated_resistance(&p.drag, eta, delta);
                let b = dense(&p.drag, eta, delta);
                assert!((a - b).amax() <= 1e-14 * b.amax(), "eta {eta} delta {delta}: {:e}", (a - b).amax());
            }
        }
    }
}
