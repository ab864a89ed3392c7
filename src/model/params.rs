//! Dimensionless parameters of the two-link swimmer.
//!
//! Units: length `l_1` (head length), force coefficient `c_t^1` (head
//! tangential drag), torque `b m` (field amplitude times head moment), time
//! `t_m = c_t^1 l_1^2 / (b m)`. Then
//!
//! * `alpha = k / (b m)`: joint stiffness over magnetic torque,
//! * `omega = Omega t_m`: field frequency,
//! * `eta = l_2 / l_1`: tail-to-head length ratio,
//! * `h`: axial field component over the rotating amplitude,
//!   `B(t) = b (cos Omega t, sin Omega t, h)`,
//! * drag coefficients of each link: translational `c_t` (along the link
//!   axis) and `c_n` (normal) in units of `c_t^1`, rotational `d_t` (about the
//!   axis) and `d_n` (about a normal) in units of `c_t^1 l_1^2`.

use super::error::{finite, non_negative, positive, ModelError};

/// Resistance coefficients of one axisymmetric link (dimensionless, see the
/// module documentation).
///
/// Hydrodynamic force and torque on the link (about its centre):
/// `f = -(c_t t t^T + c_n (I - t t^T)) v`, `tau = -(d_t t t^T + d_n (I - t t^T)) w`,
/// with `t` the unit axis, `v` the centre velocity and `w` the angular velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkDrag {
    /// Translational drag along the axis.
    pub c_t: f64,
    /// Translational drag normal to the axis.
    pub c_n: f64,
    /// Rotational drag about the axis (may be 0).
    pub d_t: f64,
    /// Rotational drag about a normal.
    pub d_n: f64,
}

impl LinkDrag {
    /// The paper's slender-link approximation for a link of length `l` (in
    /// units of `l_1`) whose tangential coefficient is `c_t`:
    /// `c_n = 2 c_t`, `d_t = 0`, `d_n = c_n l^2 / 12`.
    pub fn slender(c_t: f64, l: f64) -> Self {
        let c_n = 2.0 * c_t;
        LinkDrag { c_t, c_n, d_t: 0.0, d_n: c_n * l * l / 12.0 }
    }

    fn validate(&self, link: &'static [&'static str; 4]) -> Result<(), ModelError> {
        positive(link[0], self.c_t)?;
        positive(link[1], self.c_n)?;
        non_negative(link[2], self.d_t)?;
        positive(link[3], self.d_n)?;
        Ok(())
    }
}

/// Drag coefficients of head (link 1) and tail (link 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragCoefficients {
    /// Head (magnetic link).
    pub head: LinkDrag,
    /// Tail (passive link).
    pub tail: LinkDrag,
}

impl DragCoefficients {
    /// Slender links of lengths 1 and `eta` with drag proportional to length
    /// (the paper's eq. FuLe1): head `c_t = 1`, tail `c_t = eta`, each with
    /// `c_n = 2 c_t`, `d_t = 0`, `d_n = c_n l^2 / 12`.
    pub fn slender(eta: f64) -> Self {
        DragCoefficients { head: LinkDrag::slender(1.0, 1.0), tail: LinkDrag::slender(eta, eta) }
    }
}

/// The complete dimensionless parameter set of the swimmer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// `alpha = k / (b m) >= 0`.
    pub alpha: f64,
    /// `omega = Omega t_m`; positive for a field turning counter-clockwise about `+z`.
    pub omega: f64,
    /// `eta = l_2 / l_1 > 0`.
    pub eta: f64,
    /// Axial field component `h` (field `b (cos Omega t, sin Omega t, h)`).
    pub h: f64,
    /// Per-link drag coefficients.
    pub drag: DragCoefficients,
}

impl Params {
    /// The paper's simplified case: `eta = 1`, `h = 0`, both links with
    /// `c_t = 1`, `c_n = 2`, `d_t = 0`, `d_n = 1/6`.
    pub fn paper_simplified(alpha: f64, omega: f64) -> Result<Self, ModelError> {
        Self::slender(alpha, omega, 1.0, 0.0)
    }

    /// Slender links of length ratio `eta` (eq. FuLe1 of the paper) and axial field `h`.
    pub fn slender(alpha: f64, omega: f64, eta: f64, h: f64) -> Result<Self, ModelError> {
        positive("eta", eta)?;
        Params { alpha, omega, eta, h, drag: DragCoefficients::slender(eta) }.validated()
    }

    /// Check every field: finite values, `alpha >= 0`, `eta > 0`, `c_t, c_n, d_n > 0`, `d_t >= 0`.
    pub fn validate(&self) -> Result<(), ModelError> {
        non_negative("alpha", self.alpha)?;
        finite("omega", self.omega)?;
        positive("eta", self.eta)?;
        finite("h", self.h)?;
        self.drag.head.validate(&["head.c_t", "head.c_n", "head.d_t", "head.d_n"])?;
        self.drag.tail.validate(&["tail.c_t", "tail.c_n", "tail.d_t", "tail.d_n"])?;
        Ok(())
    }

    /// `self` if valid, else the first error.
    pub fn validated(self) -> Result<Self, ModelError> {
        self.validate().map(|_| self)
    }

    /// The same parameters at another frequency.
    pub fn with_omega(mut self, omega: f64) -> Self {
        self.omega = omega;
        self
    }

    /// True when the parameters are exactly the paper's simplified case
    /// (any `alpha`, `omega`).
    pub fn is_paper_simplified(&self) -> bool {
        self.eta == 1.0 && self.h == 0.0 && self.drag == DragCoefficients::slender(1.0)
    }
}
