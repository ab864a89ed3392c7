//! The key numbers of one parameter set: `omega_0`, the step-out and the
//! optimum frequencies, in nondimensional units (`1/t_m`, `l_1`, `l_1/t_m`)
//! and, from physical parameters, in Hz, um/s and um per field cycle.
//!
//! Nothing here is computed anew: `h = 0` uses
//! [`crate::analysis::bifurcation_diagram`] (tumbling, `omega_0`, helical
//! branches, step-out) and [`crate::branches::helical_optimum`] (closed-form
//! `omega_v`, `omega_z` on helical branch `{1+}`); `h != 0` (no planar
//! tumbling) uses the stable helical family of
//! [`crate::analysis::conic_diagram`] that is stable from the lowest
//! frequency on (the state reached by raising the frequency from rest; ties
//! go to the family swimming towards `+z`) for the step-out *and* the optima (the
//! best continued point refined by golden section over the family's
//! closed-form points), so that all three belong to one family (`family`).

use super::ReportError;
use crate::analysis::{bifurcation_diagram, ConicFamily, Diagram, DiagramSettings, SearchReason, StepOut, SwimmerBranch};
use crate::branches::{self, Quantity, Twin};
use crate::model::{ModelVariant, Params, PhysicalParams, Swimmer, Units};

/// How much work a report does: the continuation settings of the diagram and
/// the number of samples of closed-form curves.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolution {
    /// Settings of the bifurcation diagram (`omega_max` is the step-out search limit).
    pub diagram: DiagramSettings,
    /// Samples per closed-form curve (figures, `h != 0` branches).
    pub samples: usize,
}

impl Default for Resolution {
    fn default() -> Self {
        Resolution {
            diagram: DiagramSettings::default(),
            samples: 300,
        }
    }
}

impl Resolution {
    /// The same with the step-out search (continuation and closed-form
    /// search) up to `omega_max` (in `1/t_m`).
    pub fn with_omega_max(mut self, omega_max: f64) -> Self {
        self.diagram.omega_max = omega_max;
        self.diagram.search_max = omega_max;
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
    /// The defining system converged at the point (JSON `step_out.located`).
    pub located: bool,
    /// Estimated error of `omega` (units `1/t_m`, JSON `step_out.accuracy`).
    pub accuracy: f64,
}

/// A branch point of planar tumbling where a pair of helical branches is
/// born (JSON array `branch_points`, `h = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchPointInfo {
    /// `omega` there (units `1/t_m`).
    pub omega: f64,
    /// Joint angle there (rad).
    pub delta: f64,
    /// The tumbling state it lies on: `1` (the state that loses stability at
    /// `omega_0`) or `2` (the second state T2, when it is a branch of its own).
    pub tumbling: u8,
    /// Unstable eigenvalues of the helical branches born there, at their
    /// first continued point (`0`: a stable pair, as at `omega_0`).
    pub helical_unstable: Option<usize>,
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
    /// Why the search stopped there ([`SearchReason::name`]; JSON `search_reason`).
    pub search_reason: &'static str,
    /// The helical family the step-out and the optima belong to, as
    /// `{index sign}` with the user-facing twin convention (`+` swims towards
    /// `+z`); JSON `family`.
    pub family: Option<String>,
    /// Every branch point of planar tumbling (both tumbling states) with a
    /// helical pair born there, ascending in `omega` (`h = 0`; empty for `h != 0`).
    pub branch_points: Vec<BranchPointInfo>,
    /// Remarks for a human reader (workarounds used, optimum beyond the step-out, ...).
    pub notes: Vec<String>,
    /// The diagram (for `h = 0`), for figures and CSV.
    pub diagram: Option<Diagram>,
    /// The helical families of [`crate::analysis::conic_diagram`] (for `h != 0`), for CSV.
    pub conic: Option<crate::analysis::ConicDiagram>,
    /// The stable helical branch the step-out was read from
    /// ([`Diagram::stable_helical`]).
    pub stable_helical: Option<SwimmerBranch>,
    /// Mirror twin of the helical branch the optima are taken on: `+` for
    /// `h = 0` (both twins have the same `|V_z|`), that of the stable
    /// family of [`crate::analysis::conic_diagram`] for `h != 0`.
    pub twin: Twin,
}

fn step_out_info(s: &StepOut) -> Option<StepOutInfo> {
    match *s {
        StepOut::Hopf { omega, delta, imag, located, accuracy, .. } => {
            Some(StepOutInfo { omega, kind: "hopf", delta, imag: imag.is_finite().then_some(imag), located, accuracy })
        }
        StepOut::Fold { omega, delta, located, accuracy } => Some(StepOutInfo { omega, kind: "fold", delta, imag: None, located, accuracy }),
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
    component: usize,
) -> Result<(f64, f64), ReportError> {
    if sw.params().h == 0.0 {
        let o = branches::helical_optimum(sw, component, twin, q)?;
        Ok((o.omega, o.value))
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
                "no helical branch of index 1 for this twin in the frequency range [{}, {}]",
                range.0, range.1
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
        search_reason: SearchReason::Bound.name(),
        family: None,
        notes: Vec::new(),
        diagram: None,
        conic: None,
        stable_helical: None,
        branch_points: Vec::new(),
        twin: Twin::Plus,
    };
    // h = 0: the closed-form components of the helical branches
    let comps = if p.h == 0.0 { branches::helical_components(sw).ok() } else { None };
    if p.h == 0.0 {
        let mut settings = res.diagram.clone();
        let mut d = bifurcation_diagram(sw, &settings)?;
        // a step-out off the stable branch's closed-form component: a step
        // jumped onto a neighbouring branch (two components nearly touching,
        // as for alpha <~ 1e-5). The diagram is redone with steps 4, 16, 64
        // times shorter; a retry replaces it only if it resolves the jump (no
        // step-out, or a located one on the component), else the jump is
        // reported (below)
        let jumped = |d: &Diagram| {
            let d0 = d.omega_0.as_ref().map(|b| b.point.delta);
            match (&comps, d0, step_out_info(&d.step_out)) {
                (Some(cs), Some(d0), Some(so)) => off_component(sw, cs, component_at(cs, d0), &so, d.stable_helical().map(|h| &h.branch)).is_some(),
                _ => false,
            }
        };
        if jumped(&d) {
            for _ in 0..3 {
                let c = &mut settings.continuation;
                c.ds_max *= 0.25;
                c.ds = c.ds.min(c.ds_max);
                c.ds_min = c.ds_min.min(c.ds);
                let retry = bifurcation_diagram(sw, &settings)?;
                if step_out_info(&retry.step_out).is_none_or(|so| so.located && !jumped(&retry)) {
                    d = retry;
                    break;
                }
            }
        }
        s.omega_0 = d.omega_0.as_ref().map(|b| b.point.omega);
        s.delta_at_omega_0 = d.omega_0.as_ref().map(|b| b.point.delta);
        s.step_out = step_out_info(&d.step_out);
        s.search_limit = match d.step_out {
            StepOut::NotFound { search_limit } => search_limit,
            _ => d.search_limit,
        };
        s.search_reason = d.search_reason.name();
        s.family = d.stable_helical().map(|_| "{1+}".to_string());
        s.stable_helical = d.stable_helical().map(|h| h.branch.clone());
        s.branch_points = branch_points(&d);
        if s.omega_0.is_none() {
            s.notes.push(format!("no branch point found on tumbling up to omega = {:.4} (tumbling stop: {:?})", d.search_limit, d.tumbling.stop));
        }
        s.diagram = Some(d);
    } else {
        // no planar tumbling: the helical families of analysis::conic_diagram
        let settings = crate::analysis::ConicSettings {
            omega_max: res.diagram.omega_max,
            continuation: res.diagram.continuation.clone(),
            ..Default::default()
        };
        if !(settings.omega_max > settings.omega_start) {
            return Err(ReportError::Invalid(format!(
                "omega_max = {} must exceed omega = {}, where the continuation of the helical families starts for h != 0",
                super::paper::short(settings.omega_max),
                super::paper::short(settings.omega_start)
            )));
        }
        match crate::analysis::conic_diagram(sw, &settings) {
            Ok(cd) => {
                // the stable family reached by raising the frequency from
                // rest: the one whose stable part starts at the lowest
                // omega (at h = 0 the analogue is the branch born at
                // omega_0); ties go to the one swimming towards +z
                let fam = cd.stable_families().min_by(|a, b| {
                    lowest_stable_omega(a).total_cmp(&lowest_stable_omega(b)).then(b.sense.cmp(&a.sense))
                });
                match fam {
                    Some(f) => {
                        s.search_limit = f.omega_range().1;
                        s.step_out = f.step_out.as_ref().and_then(step_out_info);
                        s.notes.push(format!("h != 0: no planar tumbling; step-out of the stable helical family `{}` (analysis::conic_diagram)", f.label));
                        s.stable_helical = Some(f.branch.clone());
                        s.twin = f.twin;
                        s.family = family_label(sw, f);
                        for q in [Quantity::Speed, Quantity::Pitch] {
                            match family_optimum(sw, f, q) {
                                Ok(o) => set_optimum(&mut s, q, o.omega, o.value),
                                Err(e) => s.notes.push(format!("no {} optimum on the stable family: {e}", qname(q))),
                            }
                        }
                    }
                    None => s.notes.push(
                        "h != 0: no stable helical family found (analysis::conic_diagram)".into(),
                    ),
                }
                s.conic = Some(cd);
            }
            Err(e) => s.notes.push(format!(
                "h != 0: conic continuation failed ({e}); step-out not computed"
            )),
        }
    }
    // h != 0: the optima are those of the stable family (above); without
    // one, those of the closed-form branch {1 twin}
    // h = 0: the closed-form component whose junction with tumbling is omega_0
    let component = match (&comps, s.delta_at_omega_0) {
        (Some(cs), Some(d0)) => component_at(cs, d0),
        _ => 1,
    };
    // h = 0: the step-out must lie on the closed-form component of the
    // stable branch; a continued branch that left it (two components nearly
    // touching, as for alpha <~ 1e-5) jumped onto another branch
    if let (Some(cs), Some(so)) = (&comps, &s.step_out) {
        if let Some(note) = off_component(sw, cs, component, so, s.stable_helical.as_ref()) {
            s.notes.push(note);
            s.step_out = s.step_out.map(|so| StepOutInfo { located: false, ..so });
        }
    }
    if p.h == 0.0 || s.stable_helical.is_none() {
        for q in [Quantity::Speed, Quantity::Pitch] {
            match optimum(sw, q, res, s.twin, component) {
                Ok((w, v)) => set_optimum(&mut s, q, w, v),
                Err(e) => s.notes.push(format!("no {} optimum: {e}", qname(q))),
            }
        }
    }
    Ok(s)
}

/// The index of the closed-form component with a junction with tumbling
/// nearest to `delta_0` (the joint angle at `omega_0`); `1` if none has one.
fn component_at(comps: &[branches::HelicalComponent], delta_0: f64) -> usize {
    comps
        .iter()
        .flat_map(|c| c.junctions.iter().map(move |j| (c.index, (j.delta - delta_0).abs())))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(1, |(i, _)| i)
}

/// `Some(note)` if the step-out `so`, or the first unstable point of the
/// continued stable branch `branch` (the step's end that lost stability), does
/// not lie on the closed-form component `component` (its `delta` outside the
/// component's range, or the closed form's `omega` at its `delta` more than
/// `1e-6` relative from its own): the continuation jumped onto another branch.
fn off_component(sw: &Swimmer, comps: &[branches::HelicalComponent], component: usize, so: &StepOutInfo, branch: Option<&SwimmerBranch>) -> Option<String> {
    let c = comps.iter().find(|c| c.index == component)?;
    let first_unstable = branch.and_then(|b| b.points.windows(2).find(|w| w[0].stable() && !w[1].stable()).map(|w| (w[1].delta, w[1].omega)));
    let candidates = [("the step-out point", Some((so.delta, so.omega))), ("the first unstable continued point", first_unstable)];
    candidates.into_iter().find_map(|(what, at)| {
        let (delta, omega) = at?;
        let slack = 1e-9 * (1.0 + delta.abs());
        let outside = delta < c.delta_lo - slack || delta > c.delta_hi + slack;
        // and at its own delta the closed form must give its omega
        let w_closed = branches::helical_point_at_delta(sw, delta, Twin::Plus).map(|q| q.omega).unwrap_or(f64::NAN);
        let off = !((w_closed - omega).abs() <= 1e-6 * omega);
        (outside || off).then(|| {
            format!(
                "{what} (delta = {delta:.6}, omega = {omega:.6}) is not on the closed-form component of the stable branch (delta in [{:.3e}, {:.6}], closed-form omega there {w_closed:.6}): the continuation jumped onto another branch; the step-out is not trusted",
                c.delta_lo, c.delta_hi
            )
        })
    })
}

/// The branch points of both tumbling states at which a helical branch was
/// switched onto, ascending in `omega`.
fn branch_points(d: &Diagram) -> Vec<BranchPointInfo> {
    let mut out: Vec<BranchPointInfo> = Vec::new();
    for h in &d.helical {
        if out.iter().any(|b| (b.omega - h.from_omega).abs() <= 1e-9 * h.from_omega && b.tumbling == h.from_tumbling) {
            continue;
        }
        let tumbling = if h.from_tumbling == 2 { d.tumbling_2.as_ref() } else { Some(&d.tumbling) };
        let Some(bp) = tumbling.and_then(|t| t.bifurcations.iter().find(|b| (b.point.omega - h.from_omega).abs() <= 1e-12 * h.from_omega)) else { continue };
        out.push(BranchPointInfo {
            omega: bp.point.omega,
            delta: bp.point.delta,
            tumbling: h.from_tumbling,
            helical_unstable: h.branch.points.first().map(|p| p.n_unstable),
        });
    }
    out.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    out
}

/// The smallest `omega` at which family `f` is linearly stable (`+inf` if never).
fn lowest_stable_omega(f: &crate::analysis::ConicFamily) -> f64 {
    f.branch.points.iter().filter(|p| p.stable()).map(|p| p.omega).fold(f64::INFINITY, f64::min)
}

fn set_optimum(s: &mut Summary, q: Quantity, w: f64, v: f64) {
    if let Some(so) = &s.step_out {
        if w > so.omega {
            s.notes.push(format!("the {} optimum (omega = {w:.4}) lies beyond the step-out (unstable)", qname(q)));
        }
    }
    match q {
        Quantity::Speed => (s.omega_v, s.v_max) = (Some(w), Some(v)),
        Quantity::Pitch => (s.omega_z, s.pitch_max) = (Some(w), Some(v)),
    }
}

/// The closed-form helical point of family `f` at `omega`: among the roots of
/// the scalar equation with `f`'s mirror twin, the one nearest the family's
/// continued joint angle there.
fn family_point(sw: &Swimmer, f: &ConicFamily, omega: f64) -> Result<(usize, branches::BranchPoint), branches::BranchError> {
    let near = f.delta_at(omega).ok_or(branches::BranchError::OutOfDomain { condition: "inside the family's frequency range", name: "omega", value: omega })?;
    branches::helical_at(sw, omega)?
        .into_iter()
        .filter_map(|(k, p)| match k {
            branches::BranchKind::Helical { index, twin } if twin == f.twin => Some((index, p)),
            _ => None,
        })
        .min_by(|a, b| (a.1.delta - near).abs().total_cmp(&(b.1.delta - near).abs()))
        .filter(|(_, p)| (p.delta - near).abs() < 0.05)
        .ok_or(branches::BranchError::OutOfDomain { condition: "a closed-form root on the family", name: "omega", value: omega })
}

/// The optimum of `q` on the continued family `f` (`h != 0`): the best of its
/// points, refined by golden section over the closed-form points of the family.
fn family_optimum(sw: &Swimmer, f: &ConicFamily, q: Quantity) -> Result<branches::Optimum, branches::BranchError> {
    let pts = &f.branch.points;
    let val = |p: &crate::analysis::SwimmerPoint| match q {
        Quantity::Speed => p.vz.abs(),
        Quantity::Pitch => p.pitch.abs(),
    };
    let (i, _) = pts
        .iter()
        .enumerate()
        .max_by(|a, b| val(a.1).total_cmp(&val(b.1)))
        .ok_or(branches::BranchError::NotAvailable { reason: "empty family" })?;
    if i == 0 || i + 1 >= pts.len() {
        return Err(branches::BranchError::NotAvailable { reason: "maximum at the end of the family (no interior optimum)" });
    }
    let (a, b) = (pts[i - 1].omega.min(pts[i + 1].omega), pts[i - 1].omega.max(pts[i + 1].omega));
    branches::golden_max(|w| family_point(sw, f, w).map(|(_, p)| p), a, b, q)
}

/// `{index sign}` of family `f`: the closed-form root index at its middle
/// point and the sense of its swimming (`+`: towards `+z`).
fn family_label(sw: &Swimmer, f: &ConicFamily) -> Option<String> {
    let pts = &f.branch.points;
    let mid = pts.get(pts.len() / 2)?;
    let (index, _) = family_point(sw, f, mid.omega).ok()?;
    Some(format!("{{{}{}}}", index, if f.sense > 0 { "+" } else { "-" }))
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
