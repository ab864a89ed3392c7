//! The planar tumbling figures: the phase `beta_e` of both tumbling states
//! against `omega` with stability (the paper's Fig. BetaEsol) and the largest
//! real part of their eigenvalues (Fig. BetaEEigl).
//!
//! The paper draws four chart branches `{a, b, c, d}`. At `theta = pi` only
//! the planar phase `beta - psi` is physical, and the four chart branches are
//! two physical states, [`TumblingState::A`] and [`TumblingState::B`]
//! (`psi - beta = asin(omega r_zz)` and `pi - asin(omega r_zz)`); these are
//! the curves drawn. Stability comes from the eigenvalues of the Jacobian of
//! the reduced vector field at the closed-form state, evaluated in the
//! regular chart about the planar orientation
//! ([`crate::analysis::SwimmerProblem`], exact dual-number derivatives).

use super::figures::split_by_stability;
use super::ReportError;
use crate::analysis::SwimmerProblem;
use crate::branches::{self, BranchPoint, TumblingState};
use crate::continuation::{linearize, stability};
use crate::model::{ExpChart, Swimmer};
use crate::plot::{Chart, Color, LegendPosition, Marker, MarkerShape, Series};

/// One tumbling state sampled in `omega`: the closed-form point and the
/// largest real part of the eigenvalues there (`1/t_m`).
#[derive(Debug, Clone)]
pub struct TumblingSample {
    /// The closed-form state.
    pub point: BranchPoint,
    /// `max Re lambda_i` of the Jacobian (`1/t_m`).
    pub max_re: f64,
}

/// Largest real part of the eigenvalues of the reduced Jacobian at a
/// tumbling state `p` (chart about [`ExpChart::planar`], in which
/// `p.regular` is expressed). `None` if the eigenvalues cannot be computed.
pub fn tumbling_max_re(sw: &Swimmer, p: &BranchPoint) -> Option<f64> {
    let problem = SwimmerProblem::new(*sw, ExpChart::planar());
    let lin = linearize(&problem, &p.regular, p.omega);
    let st = stability(&lin.fx, 0.0).ok()?;
    st.eigenvalues().ok()?.iter().map(|l| l.re).reduce(f64::max)
}

/// Both tumbling states sampled at `n` frequencies from `0.02` to where
/// tumbling ends ([`branches::tumbling_existence`]), with their stability.
pub fn tumbling_samples(sw: &Swimmer, n: usize) -> Result<Vec<(TumblingState, Vec<TumblingSample>)>, ReportError> {
    let (w_max, _) = branches::tumbling_existence(sw)?;
    let lo = 0.02f64.min(0.5 * w_max);
    let mut out = Vec::new();
    for state in TumblingState::BOTH {
        let b = branches::tumbling_branch(sw, state, (lo, w_max * (1.0 - 1e-9)), n.max(20))?;
        let pts = b
            .points
            .into_iter()
            .filter_map(|p| tumbling_max_re(sw, &p).map(|m| TumblingSample { point: p, max_re: m }))
            .collect();
        out.push((state, pts));
    }
    Ok(out)
}

fn state_name(s: TumblingState) -> &'static str {
    match s {
        TumblingState::A => "state A: ψ − β = asin(ω r_zz)",
        TumblingState::B => "state B: ψ − β = π − asin(ω r_zz)",
    }
}

/// Wrap an angle to `(-pi, pi]`.
fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI {
        r - t
    } else {
        r
    }
}

/// Fig. BetaEsol: the planar phase `beta_e = beta - psi` (rad) of both
/// tumbling states against `omega`, stable solid, unstable dashed, the
/// tumbling-helical branch point `omega_0` marked.
pub fn beta_e_planar(sw: &Swimmer, title: &str, n: usize) -> Result<Chart, ReportError> {
    let mut c = Chart::new(
        format!("Planar tumbling phase β_e — {title}"),
        "ω = Ω t_m",
        "β_e = β − ψ (rad)",
    )
    .legend(LegendPosition::LowerLeft);
    let samples = tumbling_samples(sw, n)?;
    for (i, (state, pts)) in samples.iter().enumerate() {
        // a jump of the wrapped phase is a gap, not a vertical line
        let mut v: Vec<(f64, f64, bool)> = Vec::with_capacity(pts.len());
        let mut prev: Option<f64> = None;
        for s in pts {
            let b = wrap(s.point.beta);
            if prev.is_some_and(|p| (b - p).abs() > 1.0) {
                v.push((f64::NAN, f64::NAN, s.max_re <= 0.0));
            }
            v.push((s.point.omega, b, s.max_re <= 0.0));
            prev = Some(b);
        }
        let (st, un) = split_by_stability(&v);
        let col = Color::Palette(i);
        if !st.is_empty() {
            c = c.with_series(Series::new(format!("{}, stable", state_name(*state)), st).color(col).width(3));
        }
        if !un.is_empty() {
            c = c.with_series(Series::new(format!("{}, unstable", state_name(*state)), un).color(col).dashed().width(2));
        }
    }
    if let Ok(j) = branches::omega_0(sw) {
        if let Ok(p) = branches::tumbling_point(sw, j.omega, TumblingState::A) {
            c = c.with_marker(
                Marker::new(j.omega, wrap(p.beta))
                    .shape(MarkerShape::Circle)
                    .label("ω₀")
                    .legend(format!("ω₀ = {:.4}: tumbling loses stability", j.omega))
                    .color(Color::Palette(6))
                    .size(6),
            );
        }
    }
    Ok(c.y_range(-std::f64::consts::PI, std::f64::consts::PI))
}

/// Fig. BetaEEigl: `max Re lambda_i` (`1/t_m`) of both tumbling states
/// against `omega`, zero line dotted, `omega_0` marked.
pub fn tumbling_eigen(sw: &Swimmer, title: &str, n: usize) -> Result<Chart, ReportError> {
    let mut c = Chart::new(
        format!("Planar tumbling: max Re λ — {title}"),
        "ω = Ω t_m",
        "max Re λᵢ (1/t_m)",
    )
    .legend(LegendPosition::UpperLeft);
    let samples = tumbling_samples(sw, n)?;
    let mut w_hi: f64 = 0.0;
    for (i, (state, pts)) in samples.iter().enumerate() {
        let v: Vec<(f64, f64)> = pts.iter().map(|s| (s.point.omega, s.max_re)).collect();
        w_hi = w_hi.max(v.iter().map(|p| p.0).fold(0.0, f64::max));
        let s = Series::new(state_name(*state), v).color(Color::Palette(i)).width(3);
        c = c.with_series(if i == 1 { s.dashed() } else { s });
    }
    c = c.with_series(Series::new("Re λ = 0", vec![(0.0, 0.0), (w_hi, 0.0)]).dotted().color(Color::Rgb(90, 90, 90)).width(1));
    if let Ok(j) = branches::omega_0(sw) {
        c = c.with_marker(
            Marker::new(j.omega, 0.0)
                .label("ω₀")
                .legend(format!("ω₀ = {:.4}", j.omega))
                .color(Color::Palette(6))
                .size(6),
        );
    }
    Ok(c)
}
