//! The design optimum ([`nanoswim::analysis::design_optimum`]: the curve of
//! maxima `omega_v(y)` from the stationary point of the closed form in
//! `delta`, and its best point) against an independent dense maximisation:
//! the stable map cell (roots of the scalar equation at fixed `omega`, the
//! engine's stability) on a fine log grid in `f`, refined by golden section.

use nanoswim::analysis::{design_map, design_optimum, map_cell, MapAxis, MapSettings};
use nanoswim::branches::Quantity;
use nanoswim::model::{ModelVariant, PhysicalParams};

/// `(f, max)` of the stable cell's value over `f` in [0.05, 25] Hz at `y`.
fn dense_max(pp: &PhysicalParams, v: ModelVariant, axis: MapAxis, q: Quantity, y: f64) -> (f64, f64) {
    let val = |lf: f64| map_cell(pp, v, axis, y, lf.exp()).unwrap().map_or(f64::NEG_INFINITY, |c| c.value(q));
    let (a, b) = (0.05f64.ln(), 25f64.ln());
    let n = 160;
    let xs: Vec<f64> = (0..=n).map(|i| a + (b - a) * i as f64 / n as f64).collect();
    let vs: Vec<f64> = xs.iter().map(|&x| val(x)).collect();
    let k = (0..=n).max_by(|&i, &j| vs[i].total_cmp(&vs[j])).unwrap();
    assert!(k > 0 && k < n && vs[k].is_finite(), "dense maximum at the grid's end");
    let lf = golden(val, xs[k - 1], xs[k + 1]);
    (lf.exp(), val(lf))
}

/// The maximiser of `f` on `[a, b]` by golden section (written here, apart
/// from the library's), to a width of 1e-12.
fn golden(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    while b - a > 1e-12 * (1.0 + a.abs()) {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if f(x1) > f(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    0.5 * (a + b)
}

fn check(axis: MapAxis, q: Quantity, range: (f64, f64), interior: bool) {
    let pp = PhysicalParams::paper_nominal();
    let v = ModelVariant::FirstPrinciples;
    let o = design_optimum(&pp, v, axis, q, range, 25).unwrap();
    assert_eq!(o.interior, interior, "{axis:?} {q:?}: {:?}", o.best);
    assert!(o.best.stable);
    let (f, m) = dense_max(&pp, v, axis, q, o.best.y);
    assert!((o.best.value - m).abs() <= 1e-7 * m, "{axis:?} {q:?}: optimum {} vs dense {m}", o.best.value);
    assert!((o.best.f_hz - f).abs() <= 1e-3 * f, "{axis:?} {q:?}: f {} vs dense {f}", o.best.f_hz);
    // the best point on the curve: its neighbours in y are lower (interior),
    // or the range ends there
    if interior {
        for y in [o.best.y * (1.0 - 3e-3), o.best.y * (1.0 + 3e-3)] {
            let (_, mm) = dense_max(&pp, v, axis, q, y);
            assert!(mm < o.best.value, "{axis:?} {q:?}: {mm} at y = {y} above the optimum {}", o.best.value);
        }
    } else {
        assert!(o.best.y == range.0 || o.best.y == range.1, "end point {}", o.best.y);
    }
    // no grid value of the map exceeds the located optimum
    let mut s = MapSettings::paper(axis, 16, v);
    s.y = range;
    let grid = design_map(&pp, &s).unwrap();
    let top = grid.values(q).into_iter().flatten().fold(0.0f64, f64::max);
    assert!(top <= o.best.value * (1.0 + 1e-9), "{axis:?} {q:?}: grid {top} above the optimum {}", o.best.value);
}

#[test]
fn fastest_swimmer_over_f_and_eta() {
    check(MapAxis::Eta, Quantity::Speed, (0.25, 3.0), true);
}

#[test]
fn longest_pitch_over_f_and_eta_is_at_the_longest_tail() {
    check(MapAxis::Eta, Quantity::Pitch, (0.25, 3.0), false);
}

#[test]
fn fastest_swimmer_and_longest_pitch_over_f_and_k() {
    check(MapAxis::K, Quantity::Speed, (1e-17, 8e-17), true);
    check(MapAxis::K, Quantity::Pitch, (1e-17, 8e-17), true);
}
