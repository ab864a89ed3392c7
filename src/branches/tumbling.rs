//! Planar tumbling (`theta = pi`, `h = 0`): the swimmer lies in the plane of
//! the field and turns with it as a rigid body.
//!
//! At `theta = pi` rows x', y' of `g = 0` vanish identically and rows z', delta
//! read (coefficients of [`super::coefficients`], `omega` in `1/t_m`):
//!
//! * eq. TmOmegaDel (corrected): `omega(delta) = alpha delta / r_dz(delta)`;
//!   for the simplified model `r_dz = a_3/2 = -a_4`, i.e.
//!   `omega = 3 alpha delta (3 - cos d)/(3 + cos d)` (first principles) or
//!   `omega = 2 alpha delta (9 - cos^2 d)/(6 + cos d (4 + cos d / 3))` (printed `a_3`);
//! * eq. TmbBpmP (corrected, `docs/errata.md` item 8): `sin(psi - beta) = omega r_zz(delta)`.
//!
//! Only the planar phase `beta - psi` is physical at the gimbal lock (`docs/errata.md` item 13).
//! The two roots `psi - beta = asin(omega r_zz)` ([`TumblingState::A`]) and
//! `pi - asin(omega r_zz)` ([`TumblingState::B`]) are the two physical tumbling
//! states; the paper's four chart branches a-d are chart points of these two.
//! Existence: `|omega r_zz(delta)| <= 1`, and `0 < delta < pi`.

use super::coefficients::Coefficients;
use super::error::{check_delta, check_positive, BranchError};
use super::solve::{find_root, find_roots_in, RootTolerance};
use crate::model::chart::wrap_pi;
use crate::model::{DualScalar, Swimmer};
use std::f64::consts::PI;

/// Which root of `sin(psi - beta) = omega r_zz` a tumbling state is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TumblingState {
    /// `psi - beta = asin(omega r_zz)` (in `[-pi/2, pi/2]`).
    A,
    /// `psi - beta = pi - asin(omega r_zz)`.
    B,
}

impl TumblingState {
    /// Both states.
    pub const BOTH: [TumblingState; 2] = [TumblingState::A, TumblingState::B];
}

/// Smallest joint angle used when scanning `(0, pi)` (rad).
pub(crate) const DELTA_MIN: f64 = 1e-3;
/// Largest joint angle used when scanning `(0, pi)` (rad).
pub(crate) const DELTA_MAX: f64 = PI - 1e-3;

pub(crate) fn require_planar(sw: &Swimmer) -> Result<(), BranchError> {
    if sw.params().h != 0.0 {
        return Err(BranchError::NotAvailable { reason: "planar tumbling exists only for h = 0" });
    }
    check_positive("alpha", sw.params().alpha)?;
    Ok(())
}

/// eq. TmOmegaDel: the tumbling frequency `omega = alpha delta / r_dz(delta)`
/// (units `1/t_m`) at joint angle `delta` in `(0, pi)`, generic over dual numbers.
pub fn tumbling_omega<D: DualScalar>(sw: &Swimmer, delta: D) -> Result<D, BranchError> {
    require_planar(sw)?;
    check_delta(delta.re())?;
    let c = Coefficients::new(sw, delta)?;
    Ok(delta * sw.params().alpha / c.r_dz)
}

/// All joint angles in `(0, pi)` with `tumbling_omega(delta) = omega`, by
/// bracketed root finding on `alpha delta - omega r_dz(delta)` (ascending).
/// Existence of the phase (`|omega r_zz| <= 1`) is *not* checked here.
pub fn tumbling_deltas(sw: &Swimmer, omega: f64) -> Result<Vec<f64>, BranchError> {
    require_planar(sw)?;
    check_positive("omega", omega)?;
    let alpha = sw.params().alpha;
    let f = |d: f64| match Coefficients::<f64>::new(sw, d) {
        Ok(c) => alpha * d - omega * c.r_dz,
        Err(_) => f64::NAN,
    };
    let roots = find_roots_in(f, DELTA_MIN, DELTA_MAX, 128, RootTolerance::default())?;
    if roots.is_empty() {
        // a stiff joint (or a short tail) bends less than the scan limit: look below it
        return find_roots_in(f, 1e-6 * DELTA_MIN, DELTA_MIN, 64, RootTolerance::default());
    }
    Ok(roots)
}

/// The tumbling joint angle at `omega`: the smallest root of
/// [`tumbling_deltas`] (for the slender-link models `omega(delta)` is
/// increasing and the root is unique).
pub fn tumbling_delta(sw: &Swimmer, omega: f64) -> Result<f64, BranchError> {
    tumbling_deltas(sw, omega)?.first().copied().ok_or(BranchError::OutOfDomain {
        condition: "alpha delta = omega r_dz(delta) has no root with 0 < delta < pi",
        name: "omega",
        value: omega,
    })
}

/// The planar phase `beta - psi` (rad, in `[-pi, pi)`) of tumbling state
/// `state` at joint angle `delta` and frequency `omega`, from
/// `sin(psi - beta) = omega r_zz(delta)`. Fails if `|omega r_zz| > 1`.
pub fn tumbling_phase(sw: &Swimmer, delta: f64, omega: f64, state: TumblingState) -> Result<f64, BranchError> {
    require_planar(sw)?;
    check_delta(delta)?;
    check_positive("omega", omega)?;
    let c = Coefficients::<f64>::new(sw, delta)?;
    let s = omega * c.r_zz;
    if s.abs() > 1.0 {
        return Err(BranchError::OutOfDomain { condition: "|omega r_zz(delta)| <= 1", name: "omega", value: omega });
    }
    let psi_minus_beta = match state {
        TumblingState::A => s.asin(),
        TumblingState::B => PI - s.asin(),
    };
    Ok(wrap_pi(-psi_minus_beta))
}

/// The frequency range `(0, omega_max]` where planar tumbling exists:
/// `omega_max` is the first `omega(delta)` with `|omega(delta) r_zz(delta)| = 1`
/// (both states merge there), or `omega(pi^-)` if that never happens.
/// Returns `(omega_max, delta_max)`.
pub fn tumbling_existence(sw: &Swimmer) -> Result<(f64, f64), BranchError> {
    require_planar(sw)?;
    let f = |d: f64| match Coefficients::<f64>::new(sw, d) {
        Ok(c) => sw.params().alpha * d / c.r_dz * c.r_zz - 1.0,
        Err(_) => f64::NAN,
    };
    let roots = find_roots_in(f, DELTA_MIN, DELTA_MAX, 128, RootTolerance::default())?;
    let d = match roots.first() {
        Some(&d) => d,
        None => DELTA_MAX,
    };
    Ok((tumbling_omega(sw, d)?, d))
}

/// Bracketed root of `f` on `[a, b]` re-exported for the branch modules.
pub(crate) fn root(f: impl FnMut(f64) -> f64, a: f64, b: f64) -> Result<f64, BranchError> {
    find_root(f, a, b, RootTolerance::default())
}
