//! Physical (SI) parameters and their conversion to the dimensionless set.
//!
//! Each link is a prolate spheroid of semi-major axis `a = l/2` and minor
//! radius `r`, eccentricity `e = sqrt(1 - r^2/a^2)`, `L = ln((1+e)/(1-e))`.
//! Its Stokes resistance coefficients (Chwang & Wu, J. Fluid Mech. 67 (1975),
//! eqs. for the prolate spheroid; also Happel & Brenner, *Low Reynolds number
//! hydrodynamics*, and Kim & Karrila, *Microhydrodynamics*, Table 3.4) are
//!
//! * `c_t = 16 pi mu a e^3 / ((1 + e^2) L - 2 e)` (translation along the axis),
//! * `c_n = 32 pi mu a e^3 / (2 e + (3 e^2 - 1) L)` (translation normal to it),
//! * `d_t = (32/3) pi mu a^3 e^3 (1 - e^2) / (2 e - (1 - e^2) L)` (rotation about the axis),
//! * `d_n = (32/3) pi mu a^3 e^3 (2 - e^2) / ((1 + e^2) L - 2 e)` (rotation about a normal).
//!
//! They tend to the sphere values `6 pi mu a`, `8 pi mu a^3` as `e -> 0` and to
//! the slender-body values `2 pi mu l / (ln(l/r) - 1/2)`,
//! `4 pi mu l / (ln(l/r) + 1/2)`, `pi mu l^3 / (3 (ln(l/r) - 1/2))` as `e -> 1`.
//! The small-`e` cancellations are avoided with the series of `L - 2e`.
//!
//! The head's magnetic moment is its magnetisation times its volume,
//! `m = M (4/3) pi a_1 r_1^2`, along the head axis. Scales:
//! `t_m = c_t^1 l_1^2 / (b m)` (seconds), `alpha = k / (b m)`, `omega = 2 pi f t_m`.

use super::error::{finite, non_negative, positive, usable, ModelError};
use super::params::{DragCoefficients, LinkDrag, Params};
use super::resistance::LinkDragOf;
use crate::scalar::DualScalar;
use std::f64::consts::PI;

/// How the head's magnetism is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Magnetism {
    /// Magnetisation `M` in A/m; the moment is `M` times the head volume.
    Magnetization(f64),
    /// Magnetic moment `m` in A m^2.
    Moment(f64),
}

/// Physical parameters in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicalParams {
    /// Joint torsion stiffness `k` (N m per rad), `>= 0`.
    pub k: f64,
    /// Amplitude of the rotating field `b` (T), `> 0`.
    pub b: f64,
    /// Head magnetisation or moment.
    pub magnetism: Magnetism,
    /// Head length `l_1` (m).
    pub l1: f64,
    /// Tail length `l_2` (m).
    pub l2: f64,
    /// Head minor radius (m).
    pub radius1: f64,
    /// Tail minor radius (m).
    pub radius2: f64,
    /// Dynamic viscosity `mu` (Pa s).
    pub mu: f64,
    /// Axial field component over the rotating amplitude (dimensionless).
    pub h: f64,
}

/// Drag coefficients of one link in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpheroidDrag {
    /// Along-axis translational drag (N s/m).
    pub c_t: f64,
    /// Normal translational drag (N s/m).
    pub c_n: f64,
    /// Axial rotational drag (N m s).
    pub d_t: f64,
    /// Normal rotational drag (N m s).
    pub d_n: f64,
}

/// `L - 2 e = 2 (e^3/3 + e^5/5 + ...)` for small `e`; `q = 1 - e^2`.
fn l_minus_2e<D: DualScalar>(e: D, q: D) -> D {
    if e.re() < 0.5 {
        let e2 = e * e;
        let mut term = e * e2;
        let stop = 1e-18 * e.re() * e2.re();
        let mut sum = D::zero();
        let mut k = 3.0;
        while term.re() > stop {
            sum += term / k;
            term *= e2;
            k += 2.0;
        }
        sum * 2.0
    } else {
        // (1+e)/(1-e) = (1+e)^2 / (1 - e^2): no cancellation for slender links
        ((e + 1.0).powi(2) / q).ln() - e * 2.0
    }
}

/// Stokes drag of a prolate spheroid of length `length = 2a` and minor radius
/// `radius < a` in a fluid of viscosity `mu` (formulas in the module documentation).
pub fn spheroid_drag(mu: f64, length: f64, radius: f64) -> SpheroidDrag {
    let d = spheroid_drag_of(mu, length, radius);
    SpheroidDrag { c_t: d.c_t, c_n: d.c_n, d_t: d.d_t, d_n: d.d_n }
}

/// [`spheroid_drag`] with the length as a (dual) scalar, so that
/// derivatives with respect to a link's length come out exactly: the same
/// formulas (and the same series for small `e`) evaluated in `D`, SI units
/// (`c_t`, `c_n` in N s/m, `d_t`, `d_n` in N m s).
pub fn spheroid_drag_of<D: DualScalar>(mu: f64, length: D, radius: f64) -> LinkDragOf<D> {
    let a = length * 0.5;
    // q = 1 - e^2 = (r/a)^2 kept separately: 1 - e^2 from e loses all digits for slender links
    let q = (D::from(radius) / a).powi(2);
    let q = if q.re() > 1.0 { D::one() } else { q };
    let e2 = -q + 1.0;
    let e3_re = e2.re() * e2.re().sqrt();
    if e3_re < 1e-300 {
        // exact sphere
        let (t, r) = (a * (6.0 * PI * mu), a.powi(3) * (8.0 * PI * mu));
        return LinkDragOf { c_t: t, c_n: t, d_t: r, d_n: r };
    }
    let e = e2.sqrt();
    let lm = l_minus_2e(e, q);
    let l = lm + e * 2.0;
    let e3 = e2 * e;
    // denominators, each O(e^3) as e -> 0, written without cancellation
    let d_ct = lm + e2 * l; //  (1+e^2)L - 2e
    let d_cn = -lm + e2 * 3.0 * l; // 2e + (3e^2-1)L
    let d_dt = if e.re() < 0.5 { -lm + e2 * l } else { e * 2.0 - q * l }; // 2e - (1-e^2)L
    let a3 = a.powi(3);
    LinkDragOf {
        c_t: a * (16.0 * PI * mu) * e3 / d_ct,
        c_n: a * (32.0 * PI * mu) * e3 / d_cn,
        d_t: a3 * (32.0 / 3.0 * PI * mu) * e3 * q / d_dt,
        d_n: a3 * (32.0 / 3.0 * PI * mu) * e3 * (-e2 + 2.0) / d_ct,
    }
}

/// Conversion between dimensionless and physical units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// Magnetic time `t_m = c_t^1 l_1^2 / (b m)` in seconds.
    pub t_m: f64,
    /// Length unit `l_1` in metres.
    pub l1: f64,
}

impl Units {
    /// Field frequency in Hz of a dimensionless `omega`: `f = omega / (2 pi t_m)`.
    pub fn hz(&self, omega: f64) -> f64 {
        omega / (2.0 * PI * self.t_m)
    }
    /// Dimensionless `omega = 2 pi f t_m` of a frequency in Hz.
    pub fn omega(&self, f_hz: f64) -> f64 {
        2.0 * PI * f_hz * self.t_m
    }
    /// Speed in um/s of a dimensionless `t_m V / l_1`.
    pub fn um_per_s(&self, v: f64) -> f64 {
        v * self.l1 / self.t_m * 1e6
    }
    /// Length in um of a dimensionless `Delta z / l_1` (pitch in um per cycle).
    pub fn um(&self, dz: f64) -> f64 {
        dz * self.l1 * 1e6
    }
}

impl PhysicalParams {
    /// The paper's nominal set (eq. paraArt): `k = 3.25e-17 N m`, `b = 15 mT`,
    /// `M = 9000 A/m`, `l_1 = l_2 = 7.2 um`, minor radii `0.2 um`, `mu = 0.0124 Pa s`, `h = 0`.
    pub fn paper_nominal() -> Self {
        PhysicalParams {
            k: 3.25e-17,
            b: 15e-3,
            magnetism: Magnetism::Magnetization(9000.0),
            l1: 7.2e-6,
            l2: 7.2e-6,
            radius1: 0.2e-6,
            radius2: 0.2e-6,
            mu: 0.0124,
            h: 0.0,
        }
    }

    /// Check every field (finite; `k >= 0`; `b`, lengths, radii, viscosity,
    /// magnetisation `> 0`; radii below half the lengths) and the derived
    /// scales (moment, drag, `t_m`, `alpha`, drag ratios: finite, not
    /// underflowed; [`ModelError::OutOfRange`] names the inputs otherwise).
    pub fn validate(&self) -> Result<(), ModelError> {
        non_negative("k", self.k)?;
        positive("b", self.b)?;
        match self.magnetism {
            Magnetism::Magnetization(m) => positive("magnetization", m)?,
            Magnetism::Moment(m) => positive("moment", m)?,
        };
        positive("l1", self.l1)?;
        positive("l2", self.l2)?;
        positive("radius1", self.radius1)?;
        positive("radius2", self.radius2)?;
        positive("mu", self.mu)?;
        finite("h", self.h)?;
        for (link, r, l) in [(1u8, self.radius1, self.l1), (2, self.radius2, self.l2)] {
            if r >= 0.5 * l {
                return Err(ModelError::NotProlate { link, radius: r, half_length: 0.5 * l });
            }
        }
        self.check_derived()
    }

    /// The inputs, for error messages (`{:e}`, SI units).
    fn describe(&self) -> String {
        let mag = match self.magnetism {
            Magnetism::Magnetization(m) => format!("M = {m:e} A/m"),
            Magnetism::Moment(m) => format!("m = {m:e} A m^2"),
        };
        format!(
            "k = {:e} N m, b = {:e} T, {mag}, l1 = {:e} m, l2 = {:e} m, radii = {:e}, {:e} m, mu = {:e} Pa s",
            self.k, self.b, self.l1, self.l2, self.radius1, self.radius2, self.mu
        )
    }

    /// The derived scales (moment, drag, `t_m`, `alpha`, dimensionless drag)
    /// are finite and normal numbers: inputs at the ends of the double range
    /// (`l1 = 1e308`, `M = 1e308`, `radius = 1e-308`) give a
    /// [`ModelError::OutOfRange`] naming the inputs, not a NaN later.
    fn check_derived(&self) -> Result<(), ModelError> {
        const HINT: &str = "the inputs are too large or too small for double precision";
        let d = || self.describe();
        let m = usable("the head moment m (A m^2)", self.moment(), false, d, HINT)?;
        let bm = usable("the magnetic torque b m (N m)", self.b * m, false, d, HINT)?;
        let (h1, h2) = self.link_drag();
        for (name, v) in [
            ("the head drag c_t (N s/m)", h1.c_t),
            ("the head drag c_n (N s/m)", h1.c_n),
            ("the head drag d_n (N m s)", h1.d_n),
            ("the tail drag c_t (N s/m)", h2.c_t),
            ("the tail drag c_n (N s/m)", h2.c_n),
            ("the tail drag d_n (N m s)", h2.d_n),
        ] {
            usable(name, v, false, d, HINT)?;
        }
        usable("the head drag d_t (N m s)", h1.d_t, true, d, HINT)?;
        usable("the tail drag d_t (N m s)", h2.d_t, true, d, HINT)?;
        usable("the magnetic time t_m = c_t l1^2 / (b m) (s)", h1.c_t * self.l1 * self.l1 / bm, false, d, HINT)?;
        usable("alpha = k / (b m)", self.k / bm, self.k == 0.0, d, HINT)?;
        let l2 = self.l1 * self.l1;
        for (name, v) in [
            ("the tail drag ratio c_t^2 / c_t^1", h2.c_t / h1.c_t),
            ("the tail drag ratio c_n^2 / c_t^1", h2.c_n / h1.c_t),
            ("the head drag ratio d_n^1 / (c_t^1 l1^2)", h1.d_n / (h1.c_t * l2)),
            ("the tail drag ratio d_n^2 / (c_t^1 l1^2)", h2.d_n / (h1.c_t * l2)),
            ("eta = l2 / l1", self.l2 / self.l1),
        ] {
            usable(name, v, false, d, HINT)?;
        }
        Ok(())
    }

    /// Head magnetic moment `m` in A m^2.
    pub fn moment(&self) -> f64 {
        match self.magnetism {
            Magnetism::Moment(m) => m,
            Magnetism::Magnetization(m) => m * 4.0 / 3.0 * PI * 0.5 * self.l1 * self.radius1.powi(2),
        }
    }

    /// SI drag coefficients of (head, tail).
    pub fn link_drag(&self) -> (SpheroidDrag, SpheroidDrag) {
        (spheroid_drag(self.mu, self.l1, self.radius1), spheroid_drag(self.mu, self.l2, self.radius2))
    }

    /// The tail's dimensionless drag ([`Params::drag`]'s `tail`) when its
    /// length is `l_2 = eta l_1` (radius, head and fluid unchanged), with
    /// `eta` a (dual) scalar: the spheroid drag ([`spheroid_drag_of`]) over
    /// the head's `c_t¹` (translation) and `c_t¹ l_1²` (rotation).
    pub fn tail_drag_of<D: DualScalar>(&self, eta: D) -> LinkDragOf<D> {
        let ct = spheroid_drag(self.mu, self.l1, self.radius1).c_t;
        let rot = ct * self.l1 * self.l1;
        let d = spheroid_drag_of(self.mu, eta * self.l1, self.radius2);
        LinkDragOf { c_t: d.c_t / ct, c_n: d.c_n / ct, d_t: d.d_t / rot, d_n: d.d_n / rot }
    }

    /// `alpha = k / (b m)`.
    pub fn alpha(&self) -> f64 {
        self.k / (self.b * self.moment())
    }

    /// Time and length units.
    pub fn units(&self) -> Result<Units, ModelError> {
        self.validate()?;
        let (head, _) = self.link_drag();
        Ok(Units { t_m: head.c_t * self.l1 * self.l1 / (self.b * self.moment()), l1: self.l1 })
    }

    /// Dimensionless parameters at the field frequency `f_hz` (Hz).
    ///
    /// Errors: those of [`PhysicalParams::validate`], a non-finite `f_hz`, and
    /// an `omega = 2 pi f t_m` that overflows or underflows ([`ModelError::OutOfRange`]).
    pub fn to_params(&self, f_hz: f64) -> Result<Params, ModelError> {
        self.validate()?;
        finite("f_hz", f_hz)?;
        let units = self.units()?;
        usable("omega = 2 pi f t_m", units.omega(f_hz), f_hz == 0.0, || format!("f = {f_hz:e} Hz, t_m = {:e} s", units.t_m), "the field frequency is too small or too large for these parameters")?;
        let (h1, h2) = self.link_drag();
        let ct = h1.c_t;
        let l2 = self.l1 * self.l1;
        let dimless = |d: SpheroidDrag| LinkDrag { c_t: d.c_t / ct, c_n: d.c_n / ct, d_t: d.d_t / (ct * l2), d_n: d.d_n / (ct * l2) };
        Params {
            alpha: self.alpha(),
            omega: units.omega(f_hz),
            eta: self.l2 / self.l1,
            h: self.h,
            drag: DragCoefficients { head: dimless(h1), tail: dimless(h2) },
        }
        .validated()
    }
}
