//! The key numbers of one parameter set: `omega_0`, the step-out and the
//! optimum frequencies, in nondimensional units (`1/t_m`, `l_1`, `l_1/t_m`)
//! and, from physical parameters, in Hz, um/s and um per field cycle.
//!
//! Nothing here is computed anew: `h = 0` uses
//! [`crate::analysis::bifurcation_diagram`] (tumbling, `omega_0`, helical
//! branches, step-out) and [`crate::branches::helical_optimum`] (closed-form
//! `omega_v`, `omega_z` on helical branch `{1+}`); `h != 0` (no planar
//! tumbling) uses the conic closed forms [`crate::branches::helical_branches`]
//! and [`crate::branches::optimum_on_branch`] for the optima, and the stable
//! helical family of [`crate::analysis::conic_diagram`] for the step-out.

use super::ReportError;
use crate::analysis::{
    bifurcation_diagram, continue_branch, first_loss_of_stability, start_from_guess, Diagram,
    DiagramSettings, StepOut, SwimmerBranch,
};
use crate::branches::{self, Quantity, Twin};
use crate::continuation::StopReason;
use crate::model::{ModelVariant, Params, PhysicalParams, Swimmer, Units};

/// How much work a report does: the continuation settings of the diagram and
/// the number of samples of closed-form curves.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolution {
    /// Settings of the bifurcation diagram (`omega_max` is the step-out search limit).
    pub diagram: DiagramSettings,
    /// Samples per closed-form curve (figures, `h != 0` branches).
    pub samples: usize,
    /// Fallbacks tried in order when a diagram stops early with a
    /// continuation error (see [`diagram_robust`]).
    pub fallback: Vec<Fallback>,
}

/// A retry of the diagram with smaller steps and looser Newton tolerances
/// (a workaround for early `NewtonFailed` stops near branch points; with a
/// robust engine it never runs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fallback {
    /// Largest continuation step.
    pub ds_max: f64,
    /// Newton residual tolerance `|f|_inf`.
    pub residual_tol: f64,
    /// Newton iteration limit.
    pub newton_max_iter: usize,
}

impl Default for Resolution {
    fn default() -> Self {
        let fallback = vec![Fallback {
            ds_max: 0.2,
            residual_tol: 1e-10,
            newton_max_iter: 10,
        }];
        Resolution {
            diagram: DiagramSettings::default(),
            samples: 300,
            fallback,
        }
    }
}

impl Resolution {
    /// The same with the step-out search up to `omega_max` (in `1/t_m`).
    pub fn with_omega_max(mut self, omega_max: f64) -> Self {
        self.diagram.omega_max = omega_max;
        self
    }
}

/// The step-out of the stable helical branch (JSON object `step_out`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutInfo {
    /// `omega_s` (units `1/t_m`).
    pub omega: f64,
    /// `"hopf"` or `"fold"`.
    pub kind: &'static str,
    /// Joint angle there (rad).
    pub delta: f64,
    /// Hopf crossing frequency `|Im lambda|` (units `1/t_m`); `None` for a fold.
    pub imag: Option<f64>,
}

/// The key numbers of one dimensionless parameter set (`nanoswim summary`).
#[derive(Debug, Clone)]
pub struct Summary {
    /// `alpha = k/(b m)`.
    pub alpha: f64,
    /// `eta = l_2/l_1`.
    pub eta: f64,
    /// Axial field `h`.
    pub h: f64,
    /// Model variant.
    pub model: ModelVariant,
    /// `omega_0` (units `1/t_m`): where planar tumbling loses stability to
    /// helical swimming; `None` where no planar tumbling exists (`h != 0`).
    pub omega_0: Option<f64>,
    /// Joint angle at `omega_0` (rad).
    pub delta_at_omega_0: Option<f64>,
    /// Step-out of the stable helical branch; `None` if not found up to
    /// `search_limit` (or not computed, `h != 0`).
    pub step_out: Option<StepOutInfo>,
    /// `omega_v = argmax |V_z|` on helical branch `{1+}` (units `1/t_m`).
    pub omega_v: Option<f64>,
    /// `max t_m |V_z| / l_1`.
    pub v_max: Option<f64>,
    /// `omega_z = argmax |Delta z|` (units `1/t_m`).
    pub omega_z: Option<f64>,
    /// `max |Delta z| / l_1` (displacement per field turn).
    pub pitch_max: Option<f64>,
    /// Largest `omega` the step-out search covered (units `1/t_m`).
    pub search_limit: f64,
    /// Remarks for a human reader (workarounds used, optimum beyond the step-out, ...).
    pub notes: Vec<String>,
    /// The diagram (for `h = 0`), for figures and CSV.
    pub diagram: Option<Diagram>,
    /// The stable helical branch the step-out was read from: the diagram's
    /// [`Diagram::stable_helical`], or (workaround) [`helical_from_closed_form`].
    pub stable_helical: Option<SwimmerBranch>,
    /// Where `omega_0` came from: `"continuation"` (branch point on tumbling)
    /// or `"closed form"` ([`branches::omega_0`], when the continuation missed it).
    pub omega_0_source: &'static str,
    /// Mirror twin of the helical branch the optima are taken on: `+` for
    /// `h = 0` (both twins have the same `|V_z|`), that of the stable
    /// family of [`crate::analysis::conic_diagram`] for `h != 0`.
    pub twin: Twin,
}

/// WORKAROUND (report-local helper, remove when the engine continues
/// tumbling through `omega_0`): the stable helical branch `{1+}` continued
/// from its closed-form point just off the junction with tumbling
/// ([`branches::helical_point_at_delta`] at `0.97 delta_0`,
/// [`start_from_guess`], [`continue_branch`]) towards larger `omega`, up to
/// `omega_max`, with the continuation settings of `res` (`p_min`, `p_max` set here).
pub fn helical_from_closed_form(
    sw: &Swimmer,
    junction: &branches::Junction,
    res: &Resolution,
) -> Result<SwimmerBranch, ReportError> {
    let p = branches::helical_point_at_delta(sw, 0.97 * junction.delta, Twin::Plus)?;
    let rot = crate::model::chart::euler_zxz(p.beta, p.theta, p.psi);
    let mut cs = res.diagram.continuation.clone();
    cs.p_min = 0.5 * junction.omega;
    cs.p_max = res.diagram.omega_max;
    cs.direction = if p.omega >= junction.omega {
        crate::continuation::Direction::Forward
    } else {
        crate::continuation::Direction::Backward
    };
    let (chart, start) = start_from_guess(sw, &rot, p.delta, p.omega, &cs)?;
    Ok(continue_branch(sw, chart, start, &cs)?)
}

/// A continuation that ended on an error before the search limit.
fn stopped_early(d: &Diagram) -> Option<String> {
    let mut bad = Vec::new();
    if let StopReason::Error(e) = &d.tumbling.stop {
        bad.push(format!("tumbling: {e}"));
    }
    if d.omega_0.is_none() {
        bad.push("no omega_0 found".into());
    }
    if let Some(h) = d.stable_helical() {
        if let StopReason::Error(e) = &h.branch.stop {
            bad.push(format!("stable helical branch: {e}"));
        }
    }
    (!bad.is_empty()).then(|| bad.join("; "))
}

/// [`bifurcation_diagram`] with `res.diagram`; if that fails or a branch
/// stops early on a continuation error (or `omega_0` is missing), it is run
/// again with each `ds_max` of `res.fallback_ds_max` (smaller steps) and the
/// first complete diagram is kept. With a robust engine the first run is
/// complete and the fallback never runs. Returns the diagram and notes.
pub fn diagram_robust(
    sw: &Swimmer,
    res: &Resolution,
) -> Result<(Diagram, Vec<String>), ReportError> {
    let mut notes = Vec::new();
    let mut best: Option<Diagram> = None;
    let mut tries = vec![res.diagram.clone()];
    for f in &res.fallback {
        let mut s = res.diagram.clone();
        s.continuation.ds_max = f.ds_max.min(s.continuation.ds_max);
        s.continuation.ds = s.continuation.ds.min(s.continuation.ds_max);
        s.continuation.residual_tol = f.residual_tol.max(s.continuation.residual_tol);
        s.continuation.newton_max_iter = f.newton_max_iter.max(s.continuation.newton_max_iter);
        tries.push(s);
    }
    let mut last_err = None;
    for (i, s) in tries.iter().enumerate() {
        match bifurcation_diagram(sw, s) {
            Ok(d) => match stopped_early(&d) {
                None => {
                    if i > 0 {
                        notes.push(format!(
                            "continuation retried with ds_max = {}, residual_tol = {:e}, newton_max_iter = {} (workaround for an early stop)",
                            s.continuation.ds_max, s.continuation.residual_tol, s.continuation.newton_max_iter
                        ));
                    }
                    return Ok((d, notes));
                }
                Some(why) => {
                    notes.push(format!("{}: {why}", try_name(i, s)));
                    if best.is_none() {
                        best = Some(d);
                    }
                }
            },
            Err(e) => {
                notes.push(format!("{}: {e}", try_name(i, s)));
                last_err = Some(e);
            }
        }
    }
    match (best, last_err) {
        (Some(d), _) => Ok((d, notes)),
        (None, Some(e)) => Err(e.into()),
        (None, None) => Err(ReportError::Invalid("no diagram settings to try".into())),
    }
}

/// WORKAROUND (report-local helper; belongs in `analysis::first_loss_of_stability`):
/// the first point of `branch` where it turns from stable to unstable, read off
/// the stability recorded at the continued points, when the engine located no
/// bifurcation there. Kind: `"fold"` if `omega` turns back within two points,
/// else `"hopf"` when a complex pair became unstable (`imag` = its `|Im|`),
/// else `"fold"`. The location is that of the first unstable point (accuracy: one step).
pub fn stability_loss_from_points(branch: &SwimmerBranch) -> Option<StepOutInfo> {
    let pts = &branch.points;
    let i = (1..pts.len()).find(|&i| pts[i - 1].stable() && !pts[i].stable())?;
    let (a, b) = (&pts[i - 1], &pts[i]);
    let dir = (b.omega - a.omega).signum();
    let turns = pts[i..pts.len().min(i + 3)]
        .windows(2)
        .any(|w| (w[1].omega - w[0].omega).signum() != dir);
    let pair = b
        .eigenvalues
        .iter()
        .filter(|e| e.re > 0.0 && e.im.abs() > 1e-9)
        .map(|e| e.im.abs())
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
    let (kind, imag, at) = if turns || pair.is_none() {
        // the fold is where omega is extremal
        let j = (i.saturating_sub(1)..pts.len().min(i + 3))
            .max_by(|&x, &y| (pts[x].omega * dir).total_cmp(&(pts[y].omega * dir)))
            .unwrap_or(i);
        ("fold", None, &pts[j])
    } else {
        ("hopf", pair, b)
    };
    Some(StepOutInfo {
        omega: at.omega,
        kind,
        delta: at.delta,
        imag,
    })
}

fn try_name(i: usize, s: &DiagramSettings) -> String {
    if i == 0 {
        "diagram (default settings)".into()
    } else {
        format!("diagram retry {i} (ds_max = {})", s.continuation.ds_max)
    }
}

fn step_out_info(s: &StepOut) -> Option<StepOutInfo> {
    match *s {
        StepOut::Hopf {
            omega, delta, imag, ..
        } => Some(StepOutInfo {
            omega,
            kind: "hopf",
            delta,
            imag: imag.is_finite().then_some(imag),
        }),
        StepOut::Fold { omega, delta } => Some(StepOutInfo {
            omega,
            kind: "fold",
            delta,
            imag: None,
        }),
        StepOut::NotFound { .. } => None,
    }
}

/// `(omega, value)` of the optimum of `q` on helical branch `{1 twin}`:
/// closed form for `h = 0` (both twins have the same `|V_z|`), sampled conic
/// branch for `h != 0`.
fn optimum(
    sw: &Swimmer,
    q: Quantity,
    res: &Resolution,
    twin: Twin,
) -> Result<(f64, f64), ReportError> {
    if sw.params().h == 0.0 {
        match branches::helical_optimum(sw, 1, twin, q) {
            Ok(o) => Ok((o.omega, o.value)),
            Err(e) => {
                // WORKAROUND: the closed-form optimum's root finding failed; the same
                // optimum from the sampled branch (golden section on helical_point)
                let b = branches::helical_branch_by_delta(sw, 1, twin, res.samples.max(50))?;
                let o = branches::optimum_on_branch(&b, q).map_err(|e2| ReportError::Invalid(format!("{e}; sampled branch: {e2}")))?;
                Ok((o.omega, o.value))
            }
        }
    } else {
        let b = conic_branch_1(sw, res, twin)?;
        let o = branches::optimum_on_branch(&b, q)?;
        Ok((o.omega, o.value))
    }
}

/// Helical branch `{1 twin}` for `h != 0` sampled at `res.samples`
/// frequencies up to `res.diagram.omega_max` ([`branches::helical_branches`]).
pub fn conic_branch_1(
    sw: &Swimmer,
    res: &Resolution,
    twin: Twin,
) -> Result<branches::Branch, ReportError> {
    let range = (res.diagram.omega_start, res.diagram.omega_max);
    let bs = branches::helical_branches(sw, range, res.samples.max(3))?;
    bs.into_iter()
        .find(|b| b.kind == branches::BranchKind::Helical { index: 1, twin })
        .ok_or_else(|| {
            ReportError::Invalid(format!(
                "no helical branch {{1{}}} in the frequency range",
                twin.symbol()
            ))
        })
}

/// The key numbers of `sw` (see [`Summary`]).
pub fn summarize(sw: &Swimmer, res: &Resolution) -> Result<Summary, ReportError> {
    let p = *sw.params();
    let mut s = Summary {
        alpha: p.alpha,
        eta: p.eta,
        h: p.h,
        model: sw.variant(),
        omega_0: None,
        delta_at_omega_0: None,
        step_out: None,
        omega_v: None,
        v_max: None,
        omega_z: None,
        pitch_max: None,
        search_limit: res.diagram.omega_max,
        notes: Vec::new(),
        diagram: None,
        stable_helical: None,
        omega_0_source: "continuation",
        twin: Twin::Plus,
    };
    if p.h == 0.0 {
        let (d, notes) = diagram_robust(sw, res)?;
        s.notes = notes;
        s.omega_0 = d.omega_0.as_ref().map(|b| b.point.omega);
        s.delta_at_omega_0 = d.omega_0.as_ref().map(|b| b.point.delta);
        s.step_out = step_out_info(&d.step_out);
        s.search_limit = match d.step_out {
            StepOut::NotFound { search_limit } => search_limit,
            _ => d.search_limit,
        };
        s.stable_helical = d.stable_helical().map(|h| h.branch.clone());
        if s.step_out.is_none() {
            if let Some(so) = s
                .stable_helical
                .as_ref()
                .and_then(stability_loss_from_points)
            {
                s.notes.push(format!("step-out read off the stability of the continued points ({} near omega = {:.4}); the engine located no bifurcation there", so.kind, so.omega));
                s.step_out = Some(so);
            }
        }
        if s.omega_0.is_none() {
            // WORKAROUND: the continuation stopped before omega_0
            let j = branches::omega_0(sw)?;
            s.omega_0 = Some(j.omega);
            s.delta_at_omega_0 = Some(j.delta);
            s.omega_0_source = "closed form";
            s.notes.push(format!("omega_0 from the closed form (the continuation of tumbling stopped at omega = {:.4})", d.search_limit));
            match helical_from_closed_form(sw, &j, res) {
                Ok(b) => {
                    let so = first_loss_of_stability(&b);
                    s.step_out = step_out_info(&so);
                    if s.step_out.is_none() {
                        if let Some(so) = stability_loss_from_points(&b) {
                            s.notes.push(format!("step-out read off the stability of the continued points ({} near omega = {:.4}); the engine located no bifurcation there", so.kind, so.omega));
                            s.step_out = Some(so);
                        }
                    }
                    s.search_limit = b.points.iter().map(|p| p.omega).fold(0.0, f64::max);
                    if let StopReason::Error(e) = &b.stop {
                        s.notes.push(format!(
                            "helical branch from the closed form stopped at omega = {:.4}: {e}",
                            s.search_limit
                        ));
                    }
                    s.notes.push("step-out from the helical branch {1+} continued from its closed form next to omega_0".into());
                    s.stable_helical = Some(b);
                }
                Err(e) => s.notes.push(format!(
                    "helical continuation from the closed form failed: {e}"
                )),
            }
        }
        s.diagram = Some(d);
    } else {
        // no planar tumbling: the helical families of analysis::conic_diagram
        let settings = crate::analysis::ConicSettings {
            omega_max: res.diagram.omega_max,
            continuation: res.diagram.continuation.clone(),
            ..Default::default()
        };
        match crate::analysis::conic_diagram(sw, &settings) {
            Ok(cd) => {
                // the stable family swimming towards +z, else any stable family
                let fam = cd
                    .stable_families()
                    .find(|f| f.sense > 0)
                    .or_else(|| cd.stable_families().next());
                match fam {
                    Some(f) => {
                        s.search_limit = f.omega_range().1;
                        s.step_out = f.step_out.as_ref().and_then(step_out_info);
                        s.notes.push(format!("h != 0: no planar tumbling; step-out of the stable helical family `{}` (analysis::conic_diagram)", f.label));
                        s.stable_helical = Some(f.branch.clone());
                        s.twin = f.twin;
                    }
                    None => s.notes.push(
                        "h != 0: no stable helical family found (analysis::conic_diagram)".into(),
                    ),
                }
            }
            Err(e) => s.notes.push(format!(
                "h != 0: conic continuation failed ({e}); step-out not computed"
            )),
        }
    }
    for q in [Quantity::Speed, Quantity::Pitch] {
        match optimum(sw, q, res, s.twin) {
            Ok((w, v)) => {
                if let Some(so) = &s.step_out {
                    if w > so.omega {
                        s.notes.push(format!(
                            "the {} optimum (omega = {w:.4}) lies beyond the step-out (unstable)",
                            qname(q)
                        ));
                    }
                }
                match q {
                    Quantity::Speed => (s.omega_v, s.v_max) = (Some(w), Some(v)),
                    Quantity::Pitch => (s.omega_z, s.pitch_max) = (Some(w), Some(v)),
                }
            }
            Err(e) => s.notes.push(format!("no {} optimum: {e}", qname(q))),
        }
    }
    Ok(s)
}

fn qname(q: Quantity) -> &'static str {
    match q {
        Quantity::Speed => "speed",
        Quantity::Pitch => "pitch",
    }
}

/// The key numbers in physical units (`nanoswim physical`).
#[derive(Debug, Clone)]
pub struct PhysicalSummary {
    /// The physical parameters.
    pub physical: PhysicalParams,
    /// Their time and length units.
    pub units: Units,
    /// The dimensionless summary.
    pub summary: Summary,
}

impl PhysicalSummary {
    /// `t_m` (s).
    pub fn t_m_s(&self) -> f64 {
        self.units.t_m
    }
    /// `f_0` (Hz).
    pub fn f_0_hz(&self) -> Option<f64> {
        self.summary.omega_0.map(|w| self.units.hz(w))
    }
    /// Step-out frequency (Hz).
    pub fn step_out_hz(&self) -> Option<f64> {
        self.summary.step_out.map(|s| self.units.hz(s.omega))
    }
    /// `"hopf"`, `"fold"` or `"none"`.
    pub fn step_out_kind(&self) -> &'static str {
        self.summary.step_out.map_or("none", |s| s.kind)
    }
    /// Search limit (Hz).
    pub fn search_limit_hz(&self) -> f64 {
        self.units.hz(self.summary.search_limit)
    }
    /// `V_max` (um/s).
    pub fn v_max_um_s(&self) -> Option<f64> {
        self.summary.v_max.map(|v| self.units.um_per_s(v))
    }
    /// Frequency of `V_max` (Hz).
    pub fn f_v_hz(&self) -> Option<f64> {
        self.summary.omega_v.map(|w| self.units.hz(w))
    }
    /// Largest pitch (um per field cycle).
    pub fn pitch_max_um(&self) -> Option<f64> {
        self.summary.pitch_max.map(|v| self.units.um(v))
    }
    /// Frequency of the largest pitch (Hz).
    pub fn f_z_hz(&self) -> Option<f64> {
        self.summary.omega_z.map(|w| self.units.hz(w))
    }
}

/// The swimmer of physical parameters `pp` (spheroid drag via
/// [`PhysicalParams::to_params`]) and its units.
pub fn physical_swimmer(
    pp: &PhysicalParams,
    model: ModelVariant,
) -> Result<(Swimmer, Units), ReportError> {
    let units = pp.units()?;
    let params = pp.to_params(1.0)?;
    Ok((Swimmer::new(params, model)?, units))
}

/// [`summarize`] for physical parameters, in physical units.
pub fn summarize_physical(
    pp: &PhysicalParams,
    model: ModelVariant,
    res: &Resolution,
) -> Result<PhysicalSummary, ReportError> {
    let (sw, units) = physical_swimmer(pp, model)?;
    Ok(PhysicalSummary {
        physical: *pp,
        units,
        summary: summarize(&sw, res)?,
    })
}

/// The paper's simplified model (`eta = 1`, `h = 0`, slender links) at `alpha`.
pub fn simplified_swimmer(alpha: f64, model: ModelVariant) -> Result<Swimmer, ReportError> {
    Ok(Swimmer::new(Params::paper_simplified(alpha, 1.0)?, model)?)
}
