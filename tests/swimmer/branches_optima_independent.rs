//! The optimum frequencies `omega_v` (largest `|V_z|`) and `omega_z` (largest
//! `|Delta z|`) against an independent dense maximisation: the closed-form
//! branch sampled on a fine logarithmic grid in `omega`, the best sample's
//! neighbours refined by golden-section search in `omega`.
//!
//! The library finds the `h = 0` optimum as a root of the exact derivative in
//! `delta` ([`helical_optimum`]); this test never looks at `delta`.

use nanoswim::branches::{helical_at, helical_branches, helical_optimum, optimum_on_branch, omega_0, BranchKind, Quantity, Twin};
use nanoswim::model::{ModelVariant, Params, Swimmer};

fn value(sw: &Swimmer, omega: f64, index: usize, twin: Twin, q: Quantity) -> Option<f64> {
    let pts = helical_at(sw, omega).ok()?;
    let (_, p) = pts.into_iter().find(|(k, _)| *k == BranchKind::Helical { index, twin })?;
    Some(match q {
        Quantity::Speed => p.vz.abs(),
        Quantity::Pitch => p.pitch.abs(),
    })
}

/// Dense log-grid maximisation in `omega` over `[lo, hi]`, then golden section.
fn dense_max(sw: &Swimmer, lo: f64, hi: f64, index: usize, twin: Twin, q: Quantity) -> (f64, f64) {
    let n = 160;
    let grid: Vec<f64> = (0..=n).map(|i| lo * (hi / lo).powf(i as f64 / n as f64)).collect();
    let vals: Vec<f64> = grid.iter().map(|&w| value(sw, w, index, twin, q).unwrap_or(f64::NEG_INFINITY)).collect();
    let i = (1..n).max_by(|&a, &b| vals[a].total_cmp(&vals[b])).unwrap();
    assert!(vals[i] > vals[i - 1] && vals[i] >= vals[i + 1], "no interior maximum on the grid");
    let f = |w: f64| value(sw, w, index, twin, q).unwrap_or(f64::NEG_INFINITY);
    let (mut a, mut b) = (grid[i - 1], grid[i + 1]);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    while b - a > 1e-13 * b {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if f(x1) > f(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    let w = 0.5 * (a + b);
    (w, f(w))
}

fn swimmer(alpha: f64, eta: f64, h: f64, v: ModelVariant) -> Swimmer {
    Swimmer::new(Params::slender(alpha, 1.0, eta, h).unwrap(), v).unwrap()
}

#[test]
fn closed_form_optima_match_dense_maximisation() {
    let mut checked = 0;
    for v in [ModelVariant::FirstPrinciples, ModelVariant::PaperPrinted] {
        for (alpha, eta) in [(0.1, 1.0), (0.4, 1.0), (1.0, 1.0), (3.0, 1.0), (0.4, 0.5), (0.4, 2.0)] {
            let sw = swimmer(alpha, eta, 0.0, v);
            let w0 = omega_0(&sw).unwrap().omega;
            for q in [Quantity::Speed, Quantity::Pitch] {
                // the twins are mirror images: one dense search serves both
                let (w, val) = dense_max(&sw, w0 * (1.0 + 1e-9), w0 * 1e3, 1, Twin::Plus, q);
                for twin in Twin::BOTH {
                    let lib = helical_optimum(&sw, 1, twin, q).unwrap();
                    // the maximum is flat: its value agrees to rounding, its
                    // location to ~sqrt(eps) relative
                    assert!((lib.value - val).abs() <= 1e-11 * val, "{v:?} alpha {alpha} eta {eta} {q:?} {twin:?}: value {} vs {val}", lib.value);
                    assert!((lib.omega - w).abs() <= 2e-6 * w, "{v:?} alpha {alpha} eta {eta} {q:?} {twin:?}: omega {} vs {w}", lib.omega);
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 48);
}

#[test]
fn sampled_branch_optima_with_axial_field_match_dense_maximisation() {
    for (alpha, h) in [(0.4, 0.2), (1.0, 0.2), (1.0, 1.0)] {
        let sw = swimmer(alpha, 1.0, h, ModelVariant::FirstPrinciples);
        let branches = helical_branches(&sw, (0.05, 200.0), 120).unwrap();
        let mut checked = 0;
        for b in &branches {
            let BranchKind::Helical { index, twin } = b.kind else { continue };
            let (lo, hi) = (b.points.first().unwrap().omega, b.points.last().unwrap().omega);
            for q in [Quantity::Speed, Quantity::Pitch] {
                let Ok(lib) = optimum_on_branch(b, q) else { continue };
                let (w, val) = dense_max(&sw, lo, hi, index, twin, q);
                assert!((lib.value - val).abs() <= 1e-10 * val, "alpha {alpha} h {h} {index}{twin:?} {q:?}: {} vs {val}", lib.value);
                assert!((lib.omega - w).abs() <= 1e-5 * w, "alpha {alpha} h {h} {index}{twin:?} {q:?}: omega {} vs {w}", lib.omega);
                checked += 1;
            }
        }
        assert!(checked >= 1, "alpha {alpha} h {h}: no interior optimum");
    }
}
