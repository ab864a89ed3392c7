//! Spatial helical solutions for a planar rotating field (`h = 0`), in closed form.
//!
//! With the coefficients `r_..(delta)` of [`super::coefficients`] and the twin
//! sign `s = s_psi = +-1` (all angles in radians, `omega` in units `1/t_m`):
//!
//! * eq. HePsi (row x'): `(sin psi, cos psi) = s (-r_xy, r_xx)/sqrt(r_xx^2 + r_xy^2)`,
//!   so `psi_- = psi_+ - pi`;
//! * `P = r_yx S_p + r_yy C_p`, `u = -alpha delta / r_dz` (`u = omega cos theta`, row delta);
//! * eq. HeBeta (row y'): `sin beta = -omega P`;
//! * row z' with row delta: `cos beta = K = (alpha delta / r_dz)(r_zz - P C_p)/S_p`,
//!   independent of `omega` (this is the corrected eq. scalatHe, `docs/errata.md` item 14:
//!   `-(alpha delta/a_4)(a_3 - Y) = cos beta * (-s b_1/sqrt(a_1^2+b_1^2))`);
//! * `omega^2 = (1 - K^2) / P^2` (the closed form of eq. scalatHe for `omega^2`);
//! * eq. HeTheta: `theta = acos(u / omega) = acos(-alpha delta / (omega r_dz))`.
//!
//! Existence (`docs/errata.md` item 14): `|K| <= 1` and `|alpha delta / (omega r_dz)| <= 1`.
//! The second becomes an equality exactly where the helical family meets planar
//! tumbling (`theta = pi`, see [`super::tumbling`]). The twins are mirror
//! images: `K`, `P`, `sin psi`, `cos psi` change sign, `omega`, `theta` do not,
//! `beta_- = beta_+ + pi`, and `V_z` changes sign.

use super::coefficients::Coefficients;
use super::error::{check_delta, BranchError};
use crate::model::{DualScalar, Swimmer};

/// Mirror twin of a helical solution: the sign `s_psi` of eq. HePsi.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Twin {
    /// `s_psi = +1`: `sin psi = -r_xy / sqrt(r_xx^2 + r_xy^2)`.
    Plus,
    /// `s_psi = -1`: `psi_- = psi_+ - pi`.
    Minus,
}

impl Twin {
    /// Both twins, `Plus` first.
    pub const BOTH: [Twin; 2] = [Twin::Plus, Twin::Minus];

    /// `s_psi` as a number.
    pub fn sign(&self) -> f64 {
        match self {
            Twin::Plus => 1.0,
            Twin::Minus => -1.0,
        }
    }

    /// `"+"` or `"-"`.
    pub fn symbol(&self) -> &'static str {
        match self {
            Twin::Plus => "+",
            Twin::Minus => "-",
        }
    }
}

/// The closed-form helical solution at one joint angle (`h = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HelicalClosedForm<D: DualScalar> {
    /// `delta` (rad).
    pub delta: D,
    /// `psi` (rad), `atan2` of eq. HePsi.
    pub psi: D,
    /// `P = r_yx sin psi + r_yy cos psi`.
    pub p: D,
    /// `K = cos beta` (independent of `omega`).
    pub k: D,
    /// `u = omega cos theta = -alpha delta / r_dz`.
    pub u: D,
    /// `omega^2 = (1 - K^2)/P^2` (negative when `|K| > 1`: no solution).
    pub omega_sq: D,
}

impl<D: DualScalar> HelicalClosedForm<D> {
    /// Evaluate the closed forms at `delta` for twin `twin`. Requires `h = 0`
    /// and `0 < delta < pi`; existence is *not* checked here (see
    /// [`HelicalClosedForm::exists`]).
    pub fn new(sw: &Swimmer, delta: D, twin: Twin) -> Result<Self, BranchError> {
        if sw.params().h != 0.0 {
            return Err(BranchError::NotAvailable { reason: "closed-form helical solution needs h = 0 (use branches::conic)" });
        }
        check_delta(delta.re())?;
        let c = Coefficients::new(sw, delta)?;
        let (sp, cp) = c.psi_sin_cos(twin.sign());
        let p = c.r_yx * sp + c.r_yy * cp;
        let alpha = D::from(sw.params().alpha);
        let u = -(alpha * delta) / c.r_dz;
        let k = -u * (c.r_zz - p * cp) / sp;
        let omega_sq = (D::one() - k * k) / (p * p);
        Ok(HelicalClosedForm { delta, psi: sp.atan2(cp), p, k, u, omega_sq })
    }

    /// `omega(delta) = sqrt((1 - K^2)/P^2)`; NaN when `|K| > 1`.
    pub fn omega(&self) -> D {
        self.omega_sq.sqrt()
    }

    /// `cos theta = u / omega`.
    pub fn cos_theta(&self) -> D {
        self.u / self.omega()
    }

    /// `theta = acos(u / omega)` in `[0, pi]`.
    pub fn theta(&self) -> D {
        self.cos_theta().acos()
    }

    /// `beta = atan2(-omega P, K)`.
    pub fn beta(&self) -> D {
        (-self.omega() * self.p).atan2(self.k)
    }

    /// Both existence conditions: `|K| <= 1` and `|u| <= omega`.
    pub fn exists(&self) -> bool {
        let (k, u) = (self.k.re(), self.u.re());
        k.abs() <= 1.0 && self.omega_sq.re() >= 0.0 && u.abs() <= self.omega().re()
    }

    /// `omega(delta) - |u(delta)|`: zero where the helical family meets
    /// tumbling (`theta = pi`), positive inside the existence domain.
    pub fn margin(&self) -> D {
        let u = if self.u.re() < 0.0 { -self.u } else { self.u };
        self.omega() - u
    }

    /// The state `q_a = (beta, theta, psi, delta)`.
    pub fn state(&self) -> nalgebra::Vector4<D> {
        nalgebra::Vector4::new(self.beta(), self.theta(), self.psi, self.delta)
    }
}
