//! Optimum frequencies on a helical branch: `omega_v` (maximum `|V_z|`) and
//! `omega_z` (maximum `|Delta z|`).
//!
//! For `h = 0` the branch is explicit in `delta` ([`super::helical`]):
//! `V_z(delta) = n . T(delta) (omega(delta) n, 0)` along the closed-form
//! states, so the optimum is a root of `dV_z/d delta` (or `d(V_z/omega)/d delta`),
//! computed exactly with [`num_dual::Dual64`] and located by the bracketed
//! root finder of [`super::solve`]. For `h != 0` the optimum is refined by a
//! golden-section search in `omega` on a bracket taken from the branch samples.

use super::branch::{helical_components, helical_point, helical_point_at_delta, Branch, BranchKind, BranchPoint};
use super::error::BranchError;
use super::helical::{HelicalClosedForm, Twin};
use super::observables::equilibrium_vz;
use super::solve::{find_root_scaled, RootTolerance};
use crate::model::Swimmer;
use num_dual::Dual64;
use std::f64::consts::PI;

/// What to maximise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// `|t_m V_z / l_1|`, maximised at `omega_v`.
    Speed,
    /// `|Delta z / l_1| = |2 pi V_z / omega|`, maximised at `omega_z`.
    Pitch,
}

/// An optimum on a branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Optimum {
    /// What was maximised.
    pub quantity: Quantity,
    /// `omega_v` or `omega_z`.
    pub omega: f64,
    /// The maximal value of `|V_z|` (units `l_1/t_m`) or `|Delta z|` (units `l_1`).
    pub value: f64,
    /// The branch point there.
    pub point: BranchPoint,
}

fn value_of(p: &BranchPoint, q: Quantity) -> f64 {
    match q {
        Quantity::Speed => p.vz.abs(),
        Quantity::Pitch => p.pitch.abs(),
    }
}

/// `d/d delta` of `V_z` or `Delta z` along the closed-form branch (exact,
/// dual numbers), and its rounding scale: `V_z = n . T (omega n, 0)` is a sum
/// of terms of total size `S = |omega| sum |n_i T_ij n_j|`, so its derivative
/// carries rounding errors of about `eps S (1 + |omega'/omega|)` (times
/// `2 pi/omega` for the pitch).
fn closed_form_derivative(sw: &Swimmer, delta: f64, twin: Twin, q: Quantity) -> (f64, f64) {
    let d = Dual64::from(delta).derivative();
    let f = || -> Result<(f64, f64), BranchError> {
        let cf = HelicalClosedForm::<Dual64>::new(sw, d, twin)?;
        let omega = cf.omega();
        let state = cf.state();
        let vz = equilibrium_vz(sw, &state, omega)?;
        let t = sw.resistance(d)?.translation;
        let rot = crate::model::chart::euler_zxz(state[0], state[1], state[2]);
        let n = [rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]];
        // product-rule magnitudes of d/d delta (n_i T_ij n_j omega), and the values
        let mut terms = 0.0;
        let mut dterms = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                let (a, b, c, w) = (n[i], t[(i, j)], n[j], omega);
                terms += (a.re * b.re * c.re * w.re).abs();
                dterms += (a.eps * b.re * c.re * w.re).abs()
                    + (a.re * b.eps * c.re * w.re).abs()
                    + (a.re * b.re * c.eps * w.re).abs()
                    + (a.re * b.re * c.re * w.eps).abs();
            }
        }
        let scale = 4.0 * (dterms + terms);
        Ok(match q {
            Quantity::Speed => (vz.eps, scale),
            Quantity::Pitch => ((vz * (2.0 * PI) / omega).eps, scale * 2.0 * PI / omega.re),
        })
    };
    f().unwrap_or((f64::NAN, 0.0))
}

/// The optimum of `q` on the closed-form helical branch `{index twin}` (`h = 0`):
/// scan joint angles over the branch's component (uniform plus geometric
/// clusters at both ends), then solve
/// `d q / d delta = 0` (exact derivative) in the bracket around the best sample.
pub fn helical_optimum(sw: &Swimmer, index: usize, twin: Twin, q: Quantity) -> Result<Optimum, BranchError> {
    let comps = helical_components(sw)?;
    let comp = comps
        .iter()
        .find(|c| c.index == index)
        .ok_or(BranchError::NotAvailable { reason: "no helical component with this index" })?;
    let (lo, hi) = (comp.delta_lo, comp.delta_hi);
    let w = hi - lo;
    // uniform samples plus geometric clusters towards both ends (the optimum
    // pitch sits very close to the junction with tumbling for large alpha)
    let mut ds: Vec<f64> = (1..400).map(|i| lo + w * i as f64 / 400.0).collect();
    for k in 0..240 {
        let r = w * 0.5 * 10f64.powf(-(k as f64) / 20.0);
        ds.push(lo + r);
        ds.push(hi - r);
    }
    ds.retain(|d| *d > lo && *d < hi);
    ds.sort_by(|a, b| a.total_cmp(b));
    ds.dedup();
    let vals: Vec<f64> = ds
        .iter()
        .map(|&d| helical_point_at_delta(sw, d, twin).map(|p| value_of(&p, q)).unwrap_or(f64::NAN))
        .collect();
    let mut imax = None;
    for i in 0..vals.len() {
        if vals[i].is_finite() && imax.is_none_or(|j: usize| vals[i] > vals[j]) {
            imax = Some(i);
        }
    }
    let imax = imax.ok_or(BranchError::NotAvailable { reason: "empty branch" })?;
    if imax == 0 || imax + 1 >= ds.len() {
        return Err(BranchError::NotAvailable { reason: "maximum at the end of the branch (no interior optimum)" });
    }
    // bracket the stationary point: the neighbours of the best sample, widened
    // until the exact derivative changes sign (samples can be uneven there)
    let deriv = |d: f64| closed_form_derivative(sw, d, twin, q);
    let (mut a, mut c) = (ds[imax - 1], ds[imax + 1]);
    for k in 2..=16 {
        if deriv(a).0 * deriv(c).0 <= 0.0 {
            break;
        }
        a = ds[imax.saturating_sub(k)];
        c = ds[(imax + k).min(ds.len() - 1)];
    }
    let d = match find_root_scaled(deriv, a, c, RootTolerance::default()) {
        Ok(d) => d,
        // the derivative is at its rounding floor (very soft joints, |V_z| ~ alpha):
        // maximise the value itself by golden section in delta
        Err(_) => golden_in_delta(|d| helical_point_at_delta(sw, d, twin).map(|p| value_of(&p, q)).unwrap_or(f64::NAN), a, c),
    };
    let point = helical_point_at_delta(sw, d, twin)?;
    Ok(Optimum { quantity: q, omega: point.omega, value: value_of(&point, q), point })
}

/// The maximiser of `f` on `[a, b]` by golden section (to relative width `4 eps`).
pub(crate) fn golden_in_delta(f: impl FnMut(f64) -> f64, a: f64, b: f64) -> f64 {
    golden_section(f, a, b, 4.0 * f64::EPSILON)
}

/// The maximiser of a unimodal `f` on `[a, b]` by golden section: the
/// bracket shrinks by `(sqrt 5 - 1)/2` per evaluation until its width is at
/// most `rel * max(|b|, tiny)` (at most 200 steps).
pub fn golden_section(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, rel: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (a, b);
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..200 {
        if (b - a).abs() <= rel * b.abs().max(f64::MIN_POSITIVE) {
            break;
        }
        if f1 > f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = f(x2);
        }
    }
    if f1 > f2 { x1 } else { x2 }
}

/// The optimum of `q` on a sampled branch (any `h`): the best sample's
/// neighbours bracket it, and a golden-section search in `omega` refines it
/// (each evaluation re-solves the branch point at that `omega`).
pub fn optimum_on_branch(branch: &Branch, q: Quantity) -> Result<Optimum, BranchError> {
    let (index, twin) = match branch.kind {
        BranchKind::Helical { index, twin } => (index, twin),
        BranchKind::Tumbling { .. } => return Err(BranchError::NotAvailable { reason: "tumbling does not swim (V_z = 0)" }),
    };
    let pts = &branch.points;
    let (imax, _) = pts
        .iter()
        .enumerate()
        .max_by(|a, b| value_of(a.1, q).total_cmp(&value_of(b.1, q)))
        .ok_or(BranchError::NotAvailable { reason: "empty branch" })?;
    if imax == 0 || imax + 1 >= pts.len() {
        return Err(BranchError::NotAvailable { reason: "maximum at the end of the sampled range" });
    }
    let sw = branch.swimmer_at(pts[imax].omega)?;
    let eval = |w: f64| helical_point(&sw, w, index, twin);
    golden_max(eval, pts[imax - 1].omega, pts[imax + 1].omega, q)
}

/// Golden-section search for the maximum of `|V_z|` or `|Delta z|` over
/// `omega` in `[a, b]`, `point(omega)` giving the branch point at `omega`
/// (to relative width `1e-12`).
pub fn golden_max<F: FnMut(f64) -> Result<BranchPoint, BranchError>>(mut point: F, a: f64, b: f64, q: Quantity) -> Result<Optimum, BranchError> {
    let mut eval = |w: f64| point(w).map(|p| (value_of(&p, q), p));
    let (mut a, mut b) = (a, b);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = b - g * (b - a);
    let mut x2 = a + g * (b - a);
    let mut f1 = eval(x1)?;
    let mut f2 = eval(x2)?;
    for _ in 0..200 {
        if (b - a).abs() <= 1e-12 * b.abs() {
            break;
        }
        if f1.0 > f2.0 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = eval(x1)?;
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = eval(x2)?;
        }
    }
    let best = if f1.0 > f2.0 { f1 } else { f2 };
    Ok(Optimum { quantity: q, omega: best.1.omega, value: best.0, point: best.1 })
}
