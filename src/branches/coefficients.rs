//! The equilibrium coefficients, read off the model's frame-rotation coupling.
//!
//! The equilibria of the reduced system are `g(q_a) = 0` with
//! `g = F(Q, delta) - R_rot(delta) (omega n, 0)`, `n = Q^T e_z = (S_t S_p, S_t C_p, C_t)`
//! and `F = (0, -(S_b S_t + h C_t), -C_b S_p - S_b C_t C_p + h S_t C_p, -alpha delta)`
//! (units `b m`). `R_rot` is block diagonal in `{x', y'}` / `{z', delta}`, so the
//! four rows are
//!
//! * x': `-omega S_t (r_xx S_p + r_xy C_p) = 0`,
//! * y': `-(S_b S_t + h C_t) - omega S_t (r_yx S_p + r_yy C_p) = 0`,
//! * z': `(-C_b S_p - S_b C_t C_p + h S_t C_p) - omega C_t r_zz = 0`,
//! * delta: `-alpha delta - omega C_t r_dz = 0`.
//!
//! The six coefficients are entries of `R_rot(delta)` (units `c_t^1 l_1^2`),
//! taken from [`Swimmer::rotation_coupling`] for any `eta`, drag and variant,
//! never from the paper's tables. For the simplified model (`eta = 1`, slender
//! links) they relate to the paper's eq. SimEquaAiBi by
//! `r_xx = -sin(d) a_1 / 4`, `r_xy = -sin(d) b_1 / 4`, `r_yx = a_2`, `r_yy = b_2`,
//! `r_zz = a_3`, `r_dz = -a_4 = a_3 / 2` (`docs/errata.md` items 6, 7).

use super::error::BranchError;
use crate::model::{DualScalar, Swimmer};

/// The coefficients of the equilibrium equations at one joint angle
/// (see the module documentation), generic over dual numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients<D: DualScalar> {
    /// `R_rot[x', x']`.
    pub r_xx: D,
    /// `R_rot[x', y']`.
    pub r_xy: D,
    /// `R_rot[y', x']`.
    pub r_yx: D,
    /// `R_rot[y', y']`.
    pub r_yy: D,
    /// `R_rot[z', z']` (the paper's `a_3`).
    pub r_zz: D,
    /// `R_rot[delta, z']` (the paper's `-a_4`).
    pub r_dz: D,
}

impl<D: DualScalar> Coefficients<D> {
    /// Coefficients of `sw` at joint angle `delta` (radians).
    pub fn new(sw: &Swimmer, delta: D) -> Result<Self, BranchError> {
        let rr = sw.resistance(delta)?;
        let m = sw.rotation_coupling(&rr, delta);
        Ok(Coefficients {
            r_xx: m[(0, 0)],
            r_xy: m[(0, 1)],
            r_yx: m[(1, 0)],
            r_yy: m[(1, 1)],
            r_zz: m[(2, 2)],
            r_dz: m[(3, 2)],
        })
    }

    /// The helical head angle `psi` of twin `s = +1 | -1` from row x':
    /// `(sin psi, cos psi) = s (-r_xy, r_xx) / sqrt(r_xx^2 + r_xy^2)`
    /// (the paper's eq. HePsi with its sign convention `sin psi_+ = b_1/sqrt(a_1^2+b_1^2)`
    /// for `0 < delta < pi`). Returns `(sin psi, cos psi)`.
    pub fn psi_sin_cos(&self, s: f64) -> (D, D) {
        let nrm = (self.r_xx * self.r_xx + self.r_xy * self.r_xy).sqrt();
        (-self.r_xy * s / nrm, self.r_xx * s / nrm)
    }
}
