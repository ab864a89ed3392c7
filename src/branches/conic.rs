//! Helical solutions for any axial field `h` (conic field) and any `eta`, drag
//! and variant, through one scalar equation.
//!
//! For `sin theta != 0` (the only case for `h != 0`: planar tumbling needs
//! `h = 0`), with twin sign `s` and the coefficients of [`super::coefficients`]:
//!
//! * row x': `(sin psi, cos psi) = s (-r_xy, r_xx)/sqrt(r_xx^2 + r_xy^2)` (eq. CocPsie);
//! * row delta: `cos theta = u / omega`, `u = -alpha delta / r_dz` (eq. CocThetae),
//!   `sin theta = +sqrt(1 - cos^2 theta)`, requires `|u| < omega`;
//! * row y' (eq. CocBetae): `sin beta = -(h cos theta + omega sin theta P)/sin theta`,
//!   `P = r_yx S_p + r_yy C_p` (for `h = 0`: `sin beta = -omega P`);
//! * row z': `cos beta = (-sin beta C_t C_p + h S_t C_p - u r_zz)/S_p`;
//! * the scalar equation `E(delta, omega) = sin^2 beta + cos^2 beta - 1 = 0`.
//!
//! For `h = 0`, `E = omega^2 P^2 + K^2 - 1` (see [`super::helical`]), defined for
//! every `omega`; the root is then kept only if `|u| <= omega`.
//! The twins `s = +-1` are mirror images only for `h = 0`.

use super::coefficients::Coefficients;
use super::error::BranchError;
use super::helical::Twin;
use crate::model::{DualScalar, Swimmer};
use nalgebra::Vector4;

/// The helical unknowns at given `(delta, omega)` and twin, before imposing
/// the scalar equation (generic over dual numbers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConicTrial<D: DualScalar> {
    /// `psi` (rad).
    pub psi: D,
    /// `cos theta = u/omega`.
    pub cos_theta: D,
    /// `sin beta` from row y'.
    pub sin_beta: D,
    /// `cos beta` from row z'.
    pub cos_beta: D,
    /// `sin theta` (0 when `h = 0`, where it is not needed).
    pub sin_theta: D,
    /// Rounding scale of [`ConicTrial::scaled_residual`]: the sum of the
    /// magnitudes of the terms it is built from (`|residual| ~ eps term_scale`
    /// at an exact root); see [`crate::branches::solve::find_root_scaled`].
    pub term_scale: f64,
}

impl<D: DualScalar> ConicTrial<D> {
    /// Evaluate at joint angle `delta` and frequency `omega` for `twin`.
    /// For `h != 0` the result is NaN unless `|u| < omega`.
    pub fn new(sw: &Swimmer, delta: D, omega: D, twin: Twin) -> Result<Self, BranchError> {
        let c = Coefficients::new(sw, delta)?;
        let (sp, cp) = c.psi_sin_cos(twin.sign());
        let p = c.r_yx * sp + c.r_yy * cp;
        let alpha = D::from(sw.params().alpha);
        let h = sw.params().h;
        let u = -(alpha * delta) / c.r_dz;
        let ct = u / omega;
        let (sb, st) = if h == 0.0 {
            (-omega * p, D::zero())
        } else {
            let st = (D::one() - ct * ct).sqrt();
            (-(ct * h + omega * st * p) / st, st)
        };
        let cb = (-sb * ct * cp + st * cp * h - u * c.r_zz) / sp;
        // term magnitudes (f64): |P| terms, then those of sin beta, cos beta and E.
        // Each coefficient carries rounding relative to the largest entry of
        // R_rot (they come out of one resistance computation), not to itself.
        let a = |x: D| x.re().abs();
        let rho = [c.r_xx, c.r_xy, c.r_yx, c.r_yy, c.r_zz, c.r_dz].iter().map(|r| a(*r)).fold(0.0, f64::max);
        let p_terms = 4.0 * rho * (a(sp) + a(cp));
        let (sb_terms, st2) = if h == 0.0 {
            (omega.re().abs() * p_terms, 1.0)
        } else {
            ((a(ct) * h.abs() + omega.re().abs() * a(st) * p_terms) / a(st), a(st) * a(st))
        };
        let cb_terms = (sb_terms * a(ct * cp) + a(st * cp) * h.abs() + a(u * c.r_zz) + a(u) * a(c.r_zz)) / a(sp) + a(cb);
        let term_scale = (2.0 * (a(sb) * sb_terms + a(cb) * cb_terms) + 1.0) * st2;
        Ok(ConicTrial { psi: sp.atan2(cp), cos_theta: ct, sin_beta: sb, cos_beta: cb, sin_theta: st, term_scale })
    }

    /// The scalar equation `E = sin^2 beta + cos^2 beta - 1`.
    pub fn residual(&self) -> D {
        self.sin_beta * self.sin_beta + self.cos_beta * self.cos_beta - D::one()
    }

    /// The residual used for root finding: `E` for `h = 0`, `sin^2 theta E` for
    /// `h != 0` (smooth up to `theta = pi`, where it tends to `h^2 != 0`, so it
    /// has no spurious roots).
    pub fn scaled_residual(&self, h: f64) -> D {
        if h == 0.0 {
            self.residual()
        } else {
            self.residual() * self.sin_theta * self.sin_theta
        }
    }

    /// True when `|cos theta| <= 1` (the second existence condition).
    pub fn theta_exists(&self) -> bool {
        self.cos_theta.re().abs() <= 1.0
    }

    /// The state `q_a = (atan2(sin beta, cos beta), acos(cos theta), psi, delta)`.
    pub fn state(&self, delta: D) -> Vector4<D> {
        Vector4::new(self.sin_beta.atan2(self.cos_beta), self.cos_theta.acos(), self.psi, delta)
    }
}

/// [`scalar_equation`] and its rounding scale [`ConicTrial::term_scale`]
/// (`(NaN, 0)` outside its domain), for [`crate::branches::solve::find_root_scaled`].
pub fn scalar_equation_scaled(sw: &Swimmer, delta: f64, omega: f64, twin: Twin) -> (f64, f64) {
    match ConicTrial::<f64>::new(sw, delta, omega, twin) {
        Ok(t) => (t.scaled_residual(sw.params().h), t.term_scale),
        Err(_) => (f64::NAN, 0.0),
    }
}

/// The scalar equation as an `f64` function: `E(delta, omega)` for `h = 0`,
/// `sin^2(theta) E` for `h != 0` (NaN outside its domain or where the model is singular).
pub fn scalar_equation(sw: &Swimmer, delta: f64, omega: f64, twin: Twin) -> f64 {
    match ConicTrial::<f64>::new(sw, delta, omega, twin) {
        Ok(t) => t.scaled_residual(sw.params().h),
        Err(_) => f64::NAN,
    }
}
