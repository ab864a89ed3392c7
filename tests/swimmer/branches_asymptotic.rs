//! The large-omega expansion of the weak pair (`branches::weak_pair`, derived
//! by perturbation theory in `docs/branches.md`) against the eigenvalues of the
//! engine's exact Jacobian (`HelicalLinearization`, balanced) on helical
//! branch 1 at omega = 1e3, 1e4, 1e5.

use nanoswim::analysis::HelicalLinearization;
use nanoswim::branches::{weak_pair, BranchError, HelicalClosedForm, Twin};
use nanoswim::model::{ModelVariant, Params, Swimmer};

const ALPHAS: [f64; 6] = [0.01, 0.05, 0.4, 1.0, 10.0, 100.0];
const OMEGAS: [f64; 3] = [1e3, 1e4, 1e5];

/// The branch-1 state at `omega` (bisection of the closed form `omega(delta)`
/// near `delta = W/omega`, where it decreases monotonically), its weak
/// eigenvalue (largest real part, `Im > 0`), its own `omega` and the rounding
/// level `64 eps ||J||` of the balanced Jacobian.
fn weak_eigenvalue(sw: &Swimmer, omega: f64, w: f64) -> (f64, f64, f64, f64) {
    let om = |d: f64| HelicalClosedForm::<f64>::new(sw, d, Twin::Plus).unwrap().omega();
    let (mut lo, mut hi) = (0.5 * w / omega, 2.0 * w / omega);
    assert!(om(lo) > omega && om(hi) < omega, "no bracket at omega {omega}: {} {}", om(lo), om(hi));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if om(mid) > omega {
            lo = mid
        } else {
            hi = mid
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi {
            break;
        }
    }
    let l = HelicalLinearization::new(sw, 0.5 * (lo + hi), Twin::Plus).unwrap();
    let ev = l.eigenvalues();
    (ev[3].re, ev[3].im.abs(), l.omega, 64.0 * f64::EPSILON * l.balanced().norm())
}

fn slender(alpha: f64, eta: f64, variant: ModelVariant) -> Swimmer {
    Swimmer::new(Params::slender(alpha, 1.0, eta, 0.0).unwrap(), variant).unwrap()
}

/// First principles, eta = 1: `Re lambda = -C/omega^2` with
/// `C = 135/(512 alpha) + 27 alpha/2` to the predicted relative order
/// `K/omega^2` (plus the rounding level), and `Im lambda = omega - 45/(32 omega)`.
#[test]
fn first_principles_weak_pair_follows_the_expansion() {
    for alpha in ALPHAS {
        let sw = slender(alpha, 1.0, ModelVariant::FirstPrinciples);
        let e = weak_pair(&sw).unwrap();
        // the closed form, independently of the struct's fields
        assert!((e.c - (135.0 / (512.0 * alpha) + 13.5 * alpha)).abs() <= 1e-15 * e.c);
        for omega in OMEGAS {
            if omega < e.omega_valid {
                continue; // alpha = 100 at omega = 1e3: not yet in the regime the expansion claims
            }
            let (re, im, w, floor) = weak_eigenvalue(&sw, omega, e.omega_delta);
            let pred = e.re(w);
            let err = (re - pred).abs();
            println!("fp alpha {alpha} omega {w:e}: omega^2 Re {:.8} vs -C {:.8}, rel err {:.2e}, predicted {:.2e}, floor {:.2e}", re * w * w, -e.c, err / pred.abs(), e.tolerance(w) / pred.abs(), floor / pred.abs());
            assert!(err <= e.tolerance(w) + floor, "alpha {alpha} omega {w}: Re {re:e} vs {pred:e}");
            // the expansion is claimed where its neglected term is small
            assert!(w < e.omega_valid || e.tolerance(w) <= 0.1 * pred.abs());
            // where the rounding level is well below it, the sign is settled and the error is of the predicted order
            if floor < 0.01 * pred.abs() {
                assert!(re < 0.0 && err <= 0.1 * pred.abs(), "alpha {alpha} omega {w}");
            }
            // Im lambda - omega = -(15/64) delta = -45/(32 omega) + O(omega^-3)
            let im_err = (im - e.im(w)).abs();
            assert!(im_err <= 0.05 * (45.0 / 32.0) / w + 64.0 * floor, "alpha {alpha} omega {w}: Im {im} vs {}", e.im(w));
        }
    }
}

/// Printed model, eta = 1: the weak pair sits at `kappa omega`,
/// `kappa = sqrt(31/32)`, with `Re lambda = +(34020/31) alpha / omega^2`
/// (unstable), from `omega_valid = sqrt(10 K)`, `K = 3e3 + 1.2e6 alpha^2`, on.
#[test]
fn printed_weak_pair_follows_the_expansion() {
    for alpha in ALPHAS {
        let sw = slender(alpha, 1.0, ModelVariant::PaperPrinted);
        let e = weak_pair(&sw).unwrap();
        assert!((e.c + 34020.0 * alpha / 31.0).abs() <= 1e-15 * e.c.abs());
        for omega in OMEGAS.into_iter().filter(|&w| w >= e.omega_valid) {
            let (re, im, w, floor) = weak_eigenvalue(&sw, omega, e.omega_delta);
            let pred = e.re(w);
            println!("pp alpha {alpha} omega {w:e}: omega^2 Re {:.6} vs -C {:.6}, rel err {:.2e}, Im/omega {:.9} vs {:.9}", re * w * w, -e.c, (re - pred).abs() / pred.abs(), im / w, e.kappa);
            if w >= e.omega_valid {
                assert!((re - pred).abs() <= e.tolerance(w) + floor, "alpha {alpha} omega {w}: Re {re:e} vs {pred:e}");
                assert!(re > 0.0);
                let im_err = (im - e.im(w)).abs();
                assert!(im_err <= 0.1 * e.im_1.abs() / w + 64.0 * floor, "alpha {alpha} omega {w}: Im {im} vs {}", e.im(w));
            }
        }
    }
}

/// eta = 0.3 and 3: `weak_pair`'s general-eta closed form equals the
/// derivation run at those rational `eta` (the same perturbation theory with
/// the slender coefficients at that `eta`), and the engine's eigenvalues follow it
/// (
/// `docs/branches.md`): `W = 3 (eta + 3) / (2 eta)`, `C = -mu_2 W^2` with
/// eta = 3: `mu_2 = -(393216 alpha^2 + 127575) / (8388608 alpha)`,
/// eta = 0.3: `mu_2 = (9235609875 - 2447192163000 alpha^2) / (1792160394037 alpha)`
/// (negative `C` for alpha < 0.0614: unstable at large omega).
#[test]
fn other_eta_weak_pair_follows_the_derived_values() {
    for (eta, mu2) in [
        (3.0, (|a: f64| -(393216.0 * a * a + 127575.0) / (8388608.0 * a)) as fn(f64) -> f64),
        (0.3, |a: f64| (9235609875.0 - 2447192163000.0 * a * a) / (1792160394037.0 * a)),
    ] {
        for alpha in ALPHAS {
            let sw = slender(alpha, eta, ModelVariant::FirstPrinciples);
            let w0 = 3.0 * (eta + 3.0) / (2.0 * eta);
            let c = -mu2(alpha) * w0 * w0;
            // the general-eta closed form of weak_pair against the derivation at this eta
            let e = weak_pair(&sw).unwrap();
            assert!((e.c - c).abs() <= 1e-12 * c.abs() && (e.omega_delta - w0).abs() <= 1e-15 * w0, "eta {eta} alpha {alpha}: {} vs {c}", e.c);
            assert!(matches!(weak_pair(&slender(alpha, eta, ModelVariant::PaperPrinted)), Err(BranchError::NotAvailable { .. })));
            // the neglected term is O(delta^2) relative, as at eta = 1; its coefficient is
            // not derived here: eta = 1's bound K scaled by (W/6)^4 (delta^2 at given
            // omega, squared for the alpha^2 term of omega delta), at least K, times 4
            let k = (2.0 / (alpha * alpha) + 300.0 * alpha * alpha) * (w0 / 6.0).powi(4).max(1.0) * 4.0;
            for omega in OMEGAS.into_iter().filter(|&w| k / (w * w) < 0.1) {
                let (re, _, w, floor) = weak_eigenvalue(&sw, omega, w0);
                let pred = -c / (w * w);
                let rel = (re - pred).abs() / pred.abs();
                println!("eta {eta} alpha {alpha} omega {w:e}: omega^2 Re {:.8} vs -C {:.8}, rel err {rel:.2e}, floor {:.2e}", re * w * w, -c, floor / pred.abs());
                {
                    assert!((re - pred).abs() <= k / (w * w) * pred.abs() + floor, "eta {eta} alpha {alpha} omega {w}: Re {re:e} vs {pred:e}");
                }
            }
        }
    }
}
