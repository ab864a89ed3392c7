//! Large-`omega` expansion of the weak eigenvalue pair of the helical branch
//! `{1 +/-}` (`h = 0`), derived in `docs/branches.md` ("The weak pair at large
//! omega").
//!
//! Along branch 1, `delta -> 0` as `omega -> infinity` with `omega delta -> W`.
//! The Jacobian of the rotating-frame field then has a fast pair
//! `-c_f + i omega + O(delta)` (the joint's spring relaxation seen from the
//! rotating frame) and a weak pair (the tilt of the nearly straight, spinning
//! body), whose eigenvalue with positive imaginary part is
//!
//! `lambda = i kappa omega + mu_1 delta + mu_2 delta^2 + O(delta^3)`,
//!
//! `mu_1` imaginary and `mu_2` real, so that
//!
//! `Re lambda = -C / omega^2 + O(omega^-3)`,  `C = -mu_2 W^2`.
//!
//! Closed forms (slender links with the paper's drag law,
//! [`crate::model::DragCoefficients::slender`] at `eta = 1`, `d_t = 0`):
//!
//! * first principles: `W = 6`, `kappa = 1`, `c_f = 12 alpha`,
//!   `mu_1 = -15 i / 64`, `mu_2 = -(768 alpha^2 + 15) / (2048 alpha)`, hence
//!   `C = 135 / (512 alpha) + 27 alpha / 2` (stable: `C > 0` for every `alpha > 0`);
//! * printed model: the frame-rotation coupling of the `z'` rows is scaled by
//!   `s(delta) = a_3^printed / a_3^fp = 31/32 + 3 delta^2/128 + O(delta^4)`, which
//!   moves the weak pair off `i omega` to `kappa = sqrt(s_0) = sqrt(31/32)`, and
//!   `mu_1 = 9 i / (128 kappa)`, `mu_2 = +945 alpha / 31`: `C = -34020 alpha / 31` (`Re lambda ~ +1097.4 alpha / omega^2`,
//!   unstable at large `omega`). The same power `omega^-2`, the opposite sign,
//!   and no `1/alpha` term. Its series is in powers of `alpha delta / (1 - s_0)`
//!   (the printed pair is separated from the fast one by only `(1 - kappa) omega`),
//!   so it holds only for `omega >> 200 alpha`.
//!
//! With `d_t > 0` the rotational resistance about the head axis does not vanish
//! at `delta = 0`, `omega delta` does not tend to a constant and branch 1 does not
//! reach `omega -> infinity` (it ends in a fold): there is no such expansion.

use super::error::{check_positive, BranchError};
use crate::model::{DragCoefficients, ModelVariant, Swimmer};

/// The leading terms of the weak pair's large-`omega` expansion (see the
/// module documentation). Units `1/t_m` for rates, `omega` in `1/t_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeakPairExpansion {
    /// `C` in `Re lambda = -C / omega^2 + O(omega^-3)` (units `1/t_m^3`);
    /// positive: stable.
    pub c: f64,
    /// `kappa` in `Im lambda = kappa omega + O(1/omega)`.
    pub kappa: f64,
    /// `Im mu_1 W`: `Im lambda = kappa omega + im_1 / omega + O(omega^-2)`.
    pub im_1: f64,
    /// `W = lim omega delta` on branch 1 (rad / t_m).
    pub omega_delta: f64,
    /// Bound `K` on the first neglected term, relative:
    /// `|omega^2 Re lambda / (-C) - 1| <= K / omega^2` (`mu_3` is imaginary, so
    /// the correction to `Re lambda` is `O(delta^4)`, relative `O(omega^-2)`;
    /// `K` bounds the measured `omega^2`-coefficient with a factor 2 margin,
    /// see `docs/branches.md`).
    pub next_order: f64,
    /// Smallest `omega` from which the expansion is claimed to that accuracy
    /// (`K / omega^2 <= 0.1`).
    pub omega_valid: f64,
}

impl WeakPairExpansion {
    /// The leading real part `-C / omega^2` at `omega`.
    pub fn re(&self, omega: f64) -> f64 {
        -self.c / (omega * omega)
    }

    /// The leading imaginary part `kappa omega + im_1 / omega` at `omega`.
    pub fn im(&self, omega: f64) -> f64 {
        self.kappa * omega + self.im_1 / omega
    }

    /// Whether a computed real part `re` at `omega` agrees with `-C / omega^2`
    /// to the order the expansion predicts, with `floor` the rounding level of
    /// `re` (e.g. `64 eps ||J||` of the balanced Jacobian), at `omega >= omega_valid`:
    /// `|re - (-C/omega^2)| <= (K / omega^2) |C| / omega^2 + floor`.
    pub fn follows(&self, omega: f64, re: f64, floor: f64) -> bool {
        omega >= self.omega_valid && (re - self.re(omega)).abs() <= self.tolerance(omega) + floor
    }

    /// The predicted size of the neglected term at `omega`, `(K / omega^2) |C| / omega^2`.
    pub fn tolerance(&self, omega: f64) -> f64 {
        let w2 = omega * omega;
        self.next_order / w2 * self.c.abs() / w2
    }
}

/// The large-`omega` expansion of the weak pair of helical branch 1 of `sw`.
///
/// Available for `h = 0`, `d_t = 0` on both links and the paper's slender
/// links (`DragCoefficients::slender(eta)`): first principles at any `eta`,
/// `W = 3 (eta + 3) / (2 eta)`,
/// `C = 9 (eta + 3)^2 (24 alpha^2 (eta + 1)^8 + eta^4 (21 eta^4 + 132 eta^3 + 165 eta^2 - 126 eta - 72)) / (32 alpha eta^2 (eta + 1)^11)`,
/// `Im lambda = omega - 9 (eta + 4) / (2 (eta + 1)^4 omega)`; the printed model at `eta = 1`.
/// Otherwise [`BranchError::NotAvailable`]. `alpha` must be positive.
pub fn weak_pair(sw: &Swimmer) -> Result<WeakPairExpansion, BranchError> {
    let p = sw.params();
    let alpha = check_positive("alpha", p.alpha)?;
    if p.h != 0.0 {
        return Err(BranchError::NotAvailable { reason: "the weak-pair expansion needs h = 0" });
    }
    if p.drag.head.d_t != 0.0 || p.drag.tail.d_t != 0.0 {
        return Err(BranchError::NotAvailable { reason: "d_t > 0: branch 1 does not reach omega -> infinity (no large-omega expansion)" });
    }
    let eta = p.eta;
    if p.drag != DragCoefficients::slender(eta) {
        return Err(BranchError::NotAvailable { reason: "the weak-pair expansion is derived for the paper's slender links (DragCoefficients::slender)" });
    }
    if sw.variant() == ModelVariant::PaperPrinted && eta != 1.0 {
        return Err(BranchError::NotAvailable { reason: "the printed model's weak-pair expansion is derived at eta = 1" });
    }
    let w = 3.0 * (eta + 3.0) / (2.0 * eta);
    Ok(match sw.variant() {
        ModelVariant::FirstPrinciples => {
            // C = -mu_2 W^2, mu_2 = -(24 alpha^2 (eta+1)^8 + eta^4 q(eta)) / (8 alpha (eta+1)^11)
            let q = eta.powi(4) * ((((21.0 * eta + 132.0) * eta + 165.0) * eta - 126.0) * eta - 72.0);
            let mu_2 = -(24.0 * alpha * alpha * (eta + 1.0).powi(8) + q) / (8.0 * alpha * (eta + 1.0).powi(11));
            // measured at eta = 1; elsewhere scaled by (W/6)^4 (at least 1) with a factor 4
            let k1 = 2.0 / (alpha * alpha) + 300.0 * alpha * alpha;
            let k = if eta == 1.0 { k1 } else { 4.0 * k1 * (w / 6.0).powi(4).max(1.0) };
            WeakPairExpansion {
                c: -mu_2 * w * w,
                kappa: 1.0,
                im_1: -9.0 * (eta + 4.0) / (2.0 * (eta + 1.0).powi(4)),
                omega_delta: w,
                next_order: k,
                omega_valid: (10.0 * k).sqrt(),
            }
        }
        ModelVariant::PaperPrinted => {
            let s0: f64 = 31.0 / 32.0;
            WeakPairExpansion {
                c: -34020.0 * alpha / 31.0,
                kappa: s0.sqrt(),
                im_1: 9.0 / 128.0 / s0.sqrt() * w,
                omega_delta: w,
                next_order: 3e3 + 1.2e6 * alpha * alpha,
                omega_valid: (10.0 * (3e3 + 1.2e6 * alpha * alpha)).sqrt(),
            }
        }
    })
}

