//! Orientation charts: the ZXZ Euler angles of the paper and a regular
//! (exponential-coordinate) chart on SO(3).
//!
//! The head orientation is `R_1 = R_z(phi) R_x(theta) R_z(psi)` (extrinsic
//! ZXZ). In the frame rotating with the field, `phi` is replaced by the phase
//! lag `beta = phi - Omega t` and the relative orientation is
//! `Q = R_z(beta) R_x(theta) R_z(psi)`. The Euler chart is singular at
//! `sin(theta) = 0` (gimbal lock: only `beta - psi` is defined at `theta = pi`
//! and `beta + psi` at `theta = 0`), which is exactly where planar tumbling
//! lives. The [`ExpChart`] parametrises `Q = Q_0 exp([u]_x)` about a base
//! orientation `Q_0` and is regular for `|u| < pi`.

use super::scalar::{c, DualScalar};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// Rotation by `a` about `z`.
pub fn rot_z<D: DualScalar>(a: D) -> Matrix3<D> {
    let (s, co) = a.sin_cos();
    let (z, o) = (D::zero(), D::one());
    Matrix3::new(co, -s, z, s, co, z, z, z, o)
}

/// Rotation by `a` about `x`.
pub fn rot_x<D: DualScalar>(a: D) -> Matrix3<D> {
    let (s, co) = a.sin_cos();
    let (z, o) = (D::zero(), D::one());
    Matrix3::new(o, z, z, z, co, -s, z, s, co)
}

/// `R_z(a) R_x(b) R_z(g)`, the ZXZ Euler rotation (paper eq. Rot1).
pub fn euler_zxz<D: DualScalar>(a: D, b: D, g: D) -> Matrix3<D> {
    rot_z(a) * rot_x(b) * rot_z(g)
}

/// Body angular velocity from ZXZ Euler rates:
/// `w_body = E(theta, psi) (phi', theta', psi')` with
/// `E = [[S_t S_p, C_p, 0], [S_t C_p, -S_p, 0], [C_t, 0, 1]]`
/// (`det E = -sin theta`: singular at the gimbal lock).
pub fn euler_rate_matrix<D: DualScalar>(theta: D, psi: D) -> Matrix3<D> {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let (z, o) = (D::zero(), D::one());
    Matrix3::new(st * sp, cp, z, st * cp, -sp, z, ct, z, o)
}

/// ZXZ Euler angles of a rotation, with the gimbal lock made explicit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerAngles {
    /// First angle (`phi` in the lab, `beta` in the rotating frame), in `[-pi, pi)`.
    pub first: f64,
    /// `theta` in `[0, pi]`.
    pub theta: f64,
    /// `psi` in `[0, 2 pi)`.
    pub psi: f64,
    /// True when `sin(theta)` is below the threshold used: then only
    /// `first - psi` (at `theta = pi`) or `first + psi` (at `theta = 0`) is
    /// meaningful and `psi` is set to 0 by convention.
    pub gimbal_locked: bool,
}

impl EulerAngles {
    /// Angles of `q = R_z(first) R_x(theta) R_z(psi)`. Within `|sin theta| < 1e-9`
    /// the chart is locked and `psi = 0` is chosen.
    pub fn from_rotation(q: &Matrix3<f64>) -> Self {
        let theta = q[(2, 2)].clamp(-1.0, 1.0).acos();
        let st = (q[(0, 2)].powi(2) + q[(1, 2)].powi(2)).sqrt();
        if st < 1e-9 {
            // q = R_z(first -+ psi) R_x(theta); with psi = 0: q00 = cos(first), q10 = sin(first)
            let first = q[(1, 0)].atan2(q[(0, 0)]);
            return EulerAngles { first: wrap_pi(first), theta, psi: 0.0, gimbal_locked: true };
        }
        let first = q[(0, 2)].atan2(-q[(1, 2)]);
        let psi = q[(2, 0)].atan2(q[(2, 1)]).rem_euclid(2.0 * std::f64::consts::PI);
        EulerAngles { first: wrap_pi(first), theta, psi, gimbal_locked: false }
    }

    /// The rotation these angles describe.
    pub fn rotation(&self) -> Matrix3<f64> {
        euler_zxz(self.first, self.theta, self.psi)
    }

    /// The in-plane phase `first - psi`, the one combination that is
    /// physical at `theta = pi` (wrapped to `[-pi, pi)`).
    pub fn planar_phase(&self) -> f64 {
        wrap_pi(self.first - self.psi)
    }
}

/// Wrap an angle to `[-pi, pi)`.
pub fn wrap_pi(a: f64) -> f64 {
    use std::f64::consts::PI;
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// The rotation nearest to an (almost) orthogonal matrix `m`: Gram-Schmidt
/// on the columns, then nalgebra's iterative projection *started at that
/// guess*. (Started at the identity, as `Rotation3::from_matrix` does, the
/// iteration converges to a wrong rotation for matrices about `pi` away from
/// the identity, e.g. next to `R_x(pi)`.)
pub fn nearest_rotation(m: &Matrix3<f64>) -> Rotation3<f64> {
    let c0 = m.column(0).into_owned();
    let c0 = c0 / c0.norm();
    let c1 = m.column(1).into_owned();
    let c1 = c1 - c0 * c0.dot(&c1);
    let c1 = c1 / c1.norm();
    let c2 = c0.cross(&c1);
    let guess = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[c0, c1, c2]));
    Rotation3::from_matrix_eps(m, f64::EPSILON, 20, guess)
}

/// `[u]_x`, the cross-product matrix.
pub fn hat<D: DualScalar>(u: &Vector3<D>) -> Matrix3<D> {
    let z = D::zero();
    Matrix3::new(z, -u[2], u[1], u[2], z, -u[0], -u[1], u[0], z)
}

/// Coefficients `(sin t / t, (1 - cos t)/t^2, 1/t^2 - (1 + cos t)/(2 t sin t))`
/// as functions of `s = t^2`, smooth at `s = 0`.
///
/// Below `s = 1/4` they are summed from their Taylor series (the last one from
/// `(t/2) cot(t/2) = sum (-1)^n B_2n t^2n/(2n)!`, Bernoulli numbers), truncated
/// where the next term is below 1e-15 relative: the closed forms lose digits to
/// cancellation at small `t`, and their dual parts (the derivatives Newton and
/// the stability analysis use) lose many more.
fn so3_coefficients<D: DualScalar>(s: D) -> (D, D, D) {
    if s.re() < 0.25 {
        // a = sum (-s)^n/(2n+1)!, b = sum (-s)^n/(2n+2)!
        const A: [f64; 8] = [1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0, -1.0 / 39916800.0, 1.0 / 6227020800.0, -1.0 / 1307674368000.0];
        const B: [f64; 8] = [0.5, -1.0 / 24.0, 1.0 / 720.0, -1.0 / 40320.0, 1.0 / 3628800.0, -1.0 / 479001600.0, 1.0 / 87178291200.0, -1.0 / 20922789888000.0];
        // g = -sum_{n>=1} (-1)^n B_2n s^(n-1)/(2n)!
        const G: [f64; 7] = [
            1.0 / 12.0,
            1.0 / 720.0,
            1.0 / 30240.0,
            1.0 / 1209600.0,
            1.0 / 47900160.0,
            691.0 / 1307674368000.0,
            1.0 / 74724249600.0,
        ];
        let horner = |coef: &[f64]| coef.iter().rev().fold(D::zero(), |acc, &k| acc * s + c::<D>(k));
        (horner(&A), horner(&B), horner(&G))
    } else {
        let t = s.sqrt();
        let (st, ct) = t.sin_cos();
        let a = st / t;
        let b = (D::one() - ct) / s;
        let g = D::one() / s - (D::one() + ct) / (c::<D>(2.0) * t * st);
        (a, b, g)
    }
}

/// Rodrigues' formula `exp([u]_x) = I + a [u] + b [u]^2`.
pub fn so3_exp<D: DualScalar>(u: &Vector3<D>) -> Matrix3<D> {
    let (a, b, _) = so3_coefficients(u.dot(u));
    let k = hat(u);
    Matrix3::identity() + k * a + k * k * b
}

/// [`so3_exp`] and [`so3_right_jacobian_inv`] of the same `u` in one go
/// (the coefficients and `[u]_x^2` shared; the same operations, so the same
/// values bit for bit).
pub fn so3_exp_and_right_jacobian_inv<D: DualScalar>(u: &Vector3<D>) -> (Matrix3<D>, Matrix3<D>) {
    let (a, b, g) = so3_coefficients(u.dot(u));
    let k = hat(u);
    let kk = k * k;
    (Matrix3::identity() + k * a + kk * b, Matrix3::identity() + k * c::<D>(0.5) + kk * g)
}

/// `exp([u]_x)`, `J_r^{-1}(u)` and their partial derivatives in `u_j`,
/// exact (closed forms; the one scalar derivative `g'(|u|^2)` from a
/// `Dual64` evaluation of the coefficients):
///
/// * `d exp([u]) / d u_j = exp([u]) [J_r(u) e_j]_x` with the right Jacobian
///   `J_r = I - b [u] + c [u]^2`, `c = (1 - sin t / t) / t^2`;
/// * `d J_r^{-1} / d u_j = [e_j]/2 + g ([e_j][u] + [u][e_j]) + 2 u_j g' [u]^2`.
///
/// The values are [`so3_exp_and_right_jacobian_inv`]'s bit for bit. Generic
/// over the dual scalar (the second derivatives of the swimmer's curve
/// systems are a `Dual64` pass of the linearisation built on it).
#[allow(clippy::type_complexity)]
pub(crate) fn so3_exp_and_right_jacobian_inv_derivatives<D: DualScalar>(
    u: &Vector3<D>,
) -> (Matrix3<D>, Matrix3<D>, [Matrix3<D>; 3], [Matrix3<D>; 3]) {
    let (e, jinv) = so3_exp_and_right_jacobian_inv(u);
    let s = u.dot(u);
    let (a, b, gd) = so3_coefficients(num_dual::Dual::<D>::new(s, D::one()));
    let (a, b, g, dg) = (a.re, b.re, gd.re, gd.eps);
    // c = (1 - a)/s = sum (-s)^n/(2n+3)!
    let cc = if s.re() < 0.25 {
        const C: [f64; 8] = [1.0 / 6.0, -1.0 / 120.0, 1.0 / 5040.0, -1.0 / 362880.0, 1.0 / 39916800.0, -1.0 / 6227020800.0, 1.0 / 1307674368000.0, -1.0 / 355687428096000.0];
        C.iter().rev().fold(D::zero(), |acc, &k| acc * s + c::<D>(k))
    } else {
        (D::one() - a) / s
    };
    let k = hat(u);
    let kk = k * k;
    let jr = Matrix3::identity() - k * b + kk * cc;
    let mut de = [Matrix3::zeros(); 3];
    let mut dj = [Matrix3::zeros(); 3];
    for j in 0..3 {
        let ej = Vector3::ith(j, D::one());
        let hj = hat(&ej);
        de[j] = e * hat(&jr.column(j).into_owned());
        dj[j] = hj * c::<D>(0.5) + (hj * k + k * hj) * g + kk * (u[j] * c::<D>(2.0) * dg);
    }
    (e, jinv, de, dj)
}

/// Inverse of the right Jacobian of SO(3):
/// if `Q = Q_0 exp([u])` and `Q' = Q [w]` (body angular velocity `w`) then
/// `u' = J_r^{-1}(u) w`, `J_r^{-1} = I + [u]/2 + g(|u|) [u]^2`.
pub fn so3_right_jacobian_inv<D: DualScalar>(u: &Vector3<D>) -> Matrix3<D> {
    let (_, _, g) = so3_coefficients(u.dot(u));
    let k = hat(u);
    Matrix3::identity() + k * c::<D>(0.5) + k * k * g
}

/// Exponential coordinates `u` about a base orientation: `Q = Q_0 exp([u]_x)`.
///
/// Regular for `|u| < pi`; in particular at the gimbal lock of the Euler chart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExpChart {
    /// The base orientation `Q_0` (a rotation matrix).
    pub base: Matrix3<f64>,
}

impl ExpChart {
    /// Chart centred at `base` (re-orthonormalised by [`nearest_rotation`]).
    pub fn new(base: Matrix3<f64>) -> Self {
        ExpChart { base: nearest_rotation(&base).into_inner() }
    }

    /// Chart centred at the planar (tumbling) orientation `R_x(pi)`, i.e. `theta = pi`, `beta = psi = 0`.
    pub fn planar() -> Self {
        ExpChart { base: rot_x(std::f64::consts::PI) }
    }

    /// `Q(u) = Q_0 exp([u]_x)`.
    pub fn rotation<D: DualScalar>(&self, u: &Vector3<D>) -> Matrix3<D> {
        self.base.map(c::<D>) * so3_exp(u)
    }

    /// `u = log(Q_0^T Q)` (nalgebra's rotation logarithm of the
    /// [`nearest_rotation`]), `|u| <= pi`.
    pub fn coordinates(&self, q: &Matrix3<f64>) -> Vector3<f64> {
        nearest_rotation(&(self.base.transpose() * q)).scaled_axis()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    /// Series and closed form agree at the switch, in value and derivative
    /// (the closed form is still accurate at t = 1/2).
    #[test]
    fn so3_coefficients_continuous_at_switch() {
        let below = so3_coefficients(Dual64::new(0.25 - 1e-15, 1.0));
        let above = so3_coefficients(Dual64::new(0.25 + 1e-15, 1.0));
        for (x, y) in [(below.0, above.0), (below.1, above.1), (below.2, above.2)] {
            assert!((x.re - y.re).abs() < 1e-14, "{} {}", x.re, y.re);
            assert!((x.eps - y.eps).abs() < 1e-12, "{} {}", x.eps, y.eps);
        }
        // known values at t = 0: 1, 1/2, 1/12 with derivatives -1/6, -1/24, 1/720
        let z = so3_coefficients(Dual64::new(0.0, 1.0));
        assert!((z.2.eps - 1.0 / 720.0).abs() < 1e-16 && (z.1.eps + 1.0 / 24.0).abs() < 1e-16 && (z.0.eps + 1.0 / 6.0).abs() < 1e-16);
    }

    /// exp is a rotation, and J_r^{-1} inverts the right Jacobian
    /// `J_r = I - (1 - cos t)/t^2 [u] + (t - sin t)/t^3 [u]^2`.
    #[test]
    fn exp_and_right_jacobian() {
        for u in [Vector3::<f64>::new(0.3, -0.2, 0.1), Vector3::new(1e-5, 2e-5, 0.0), Vector3::new(1.2, 0.8, -1.5)] {
            let r = so3_exp(&u);
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
            assert!((r.determinant() - 1.0).abs() < 1e-14);
            let t = u.norm();
            let k = hat(&u);
            let jr = Matrix3::identity() - k * ((1.0 - t.cos()) / (t * t)) + k * k * ((t - t.sin()) / (t * t * t));
            assert!((so3_right_jacobian_inv(&u) * jr - Matrix3::identity()).norm() < 1e-9);
        }
    }
}
