//! `nanoswim paper`: the paper's numbers for its nominal physical parameters,
//! both model variants, beside the paper's own claims, and its figures.

use super::summary::{
    simplified_swimmer, summarize, summarize_physical, PhysicalSummary, Resolution, Summary,
};
use super::ReportError;
use crate::model::{ModelVariant, PhysicalParams};
use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The paper's claims for its nominal parameters (simplified model).
pub mod claims {
    /// Onset of helical swimming `f_0` (Hz).
    pub const F_0_HZ: f64 = 6.5;
    /// Step-out frequency (Hz).
    pub const STEP_OUT_HZ: f64 = 210.0;
    /// Largest speed (um/s).
    pub const V_MAX_UM_S: f64 = 21.2;
    /// Its frequency (Hz).
    pub const F_V_HZ: f64 = 26.8;
    /// Largest pitch (um per cycle).
    pub const PITCH_MAX_UM: f64 = 1.63;
    /// Its frequency (Hz).
    pub const F_Z_HZ: f64 = 9.27;
}

fn opt(x: Option<f64>, prec: usize) -> String {
    match x {
        Some(v) if v.is_finite() => num(v, prec),
        _ => "-".into(),
    }
}

/// `v` with `prec` decimals, in `{:e}` (with `prec` digits after the point)
/// where `|v|` is below `1e-3` or at least `1e6` (nonzero), so that small and large
/// numbers keep their digits; never a negative zero (`-0.0000` prints `0.0000`).
pub fn num(v: f64, prec: usize) -> String {
    let a = v.abs();
    let s = if v != 0.0 && v.is_finite() && !(1e-3..1e6).contains(&a) {
        format!("{v:.prec$e}")
    } else {
        format!("{v:.prec$}")
    };
    unsigned_zero(s)
}

/// `v` in its shortest round-trip form (`{}`) between `1e-3` and `1e6`, else `{:e}`.
pub fn short(v: f64) -> String {
    let a = v.abs();
    let s = if v != 0.0 && v.is_finite() && !(1e-3..1e6).contains(&a) { format!("{v:e}") } else { format!("{v}") };
    unsigned_zero(s)
}

/// An estimated error in two significant digits (`7.1e-5`), `0` when there is none.
pub fn error_num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        format!("{v:.1e}")
    }
}

/// Drop the sign of a printed zero (`-0`, `-0.000`, `-0.00e0`).
fn unsigned_zero(s: String) -> String {
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().take_while(|c| *c != 'e').all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// A human-readable block of a [`Summary`] (nondimensional units).
pub fn summary_text(s: &Summary) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "model {}   alpha = {}   eta = {}   h = {}",
        s.model.name(),
        short(s.alpha),
        short(s.eta),
        short(s.h)
    );
    let _ = writeln!(
        o,
        "  omega_0            = {}   (delta = {} rad)",
        opt(s.omega_0, 5),
        opt(s.delta_at_omega_0, 5)
    );
    match &s.step_out {
        Some(so) => {
            let _ = writeln!(
                o,
                "  step-out omega_s   = {}   ({}, delta = {} rad, |Im lambda| = {})",
                num(so.omega, 5),
                so.kind,
                num(so.delta, 5),
                opt(so.imag, 5)
            );
        }
        None => {
            let _ = writeln!(
                o,
                "  step-out           = none up to omega = {}",
                num(s.search_limit, 4)
            );
        }
    }
    let _ = writeln!(
        o,
        "  V_max t_m/l_1      = {}   at omega_v = {}",
        opt(s.v_max, 5),
        opt(s.omega_v, 5)
    );
    let _ = writeln!(
        o,
        "  pitch_max / l_1    = {}   at omega_z = {}",
        opt(s.pitch_max, 5),
        opt(s.omega_z, 5)
    );
    if s.branch_points.len() > 1 {
        for b in &s.branch_points {
            let born = match b.helical_unstable {
                Some(0) => "a stable helical pair".to_string(),
                Some(n) => format!("a helical pair with {n} unstable eigenvalues"),
                None => "a helical pair".to_string(),
            };
            let state = if b.tumbling == 2 { "tumbling T2" } else { "tumbling" };
            let _ = writeln!(o, "  branch point       = {}   on {state} (delta = {} rad): {born}", num(b.omega, 5), num(b.delta, 5));
        }
    }
    o
}

/// A human-readable block of a [`PhysicalSummary`] (Hz, um/s, um per cycle).
pub fn physical_text(p: &PhysicalSummary) -> String {
    let mut o = summary_text(&p.summary);
    let _ = writeln!(o, "  t_m = {} s", num(p.t_m_s(), 5));
    let _ = writeln!(o, "  f_0 = {} Hz", opt(p.f_0_hz(), 3));
    match p.step_out_hz() {
        Some(f) => {
            let _ = writeln!(o, "  step-out = {} Hz ({})", num(f, 2), p.step_out_kind());
        }
        None => {
            let _ = writeln!(o, "  step-out = none up to {} Hz", num(p.search_limit_hz(), 1));
        }
    }
    let _ = writeln!(
        o,
        "  V_max = {} um/s at {} Hz",
        opt(p.v_max_um_s(), 3),
        opt(p.f_v_hz(), 3)
    );
    let _ = writeln!(
        o,
        "  pitch_max = {} um/cycle at {} Hz",
        opt(p.pitch_max_um(), 4),
        opt(p.f_z_hz(), 3)
    );
    o
}

fn rel(ours: Option<f64>, paper: f64) -> String {
    match ours {
        Some(v) if v.is_finite() => format!("{:+.1} %", 100.0 * (v - paper) / paper),
        _ => "-".into(),
    }
}

/// The comparison table: one row per quantity, the paper's claim, then for
/// each column (label, summary) the value in physical units and its
/// deviation from the claim.
pub fn comparison_table(cols: &[(String, &PhysicalSummary)]) -> String {
    let mut o = String::new();
    let _ = write!(o, "{:<24}{:>12}", "quantity", "paper");
    for (label, _) in cols {
        let _ = write!(o, " | {:>26}", label);
    }
    o.push('\n');
    let _ = writeln!(o, "{}", "-".repeat(36 + 29 * cols.len()));
    let step_out_cell = |p: &PhysicalSummary| match p.step_out_hz() {
        Some(f) => (format!("{f:.1} ({})", p.step_out_kind()), Some(f)),
        None => (format!("none <= {:.0}", p.search_limit_hz()), None),
    };
    type Getter = fn(&PhysicalSummary) -> Option<f64>;
    let rows: [(&str, f64, Getter, usize); 5] = [
        ("f_0 (Hz)", claims::F_0_HZ, |p| p.f_0_hz(), 3),
        ("V_max (um/s)", claims::V_MAX_UM_S, |p| p.v_max_um_s(), 3),
        ("f_v (Hz)", claims::F_V_HZ, |p| p.f_v_hz(), 2),
        (
            "pitch_max (um/cycle)",
            claims::PITCH_MAX_UM,
            |p| p.pitch_max_um(),
            4,
        ),
        ("f_z (Hz)", claims::F_Z_HZ, |p| p.f_z_hz(), 3),
    ];
    // alpha, t_m first (no claim)
    let _ = write!(o, "{:<24}{:>12}", "alpha", "-");
    for (_, p) in cols {
        let _ = write!(o, " | {:>26}", format!("{:.5}", p.summary.alpha));
    }
    o.push('\n');
    let _ = write!(o, "{:<24}{:>12}", "t_m (s)", "-");
    for (_, p) in cols {
        let _ = write!(o, " | {:>26}", format!("{:.5}", p.t_m_s()));
    }
    o.push('\n');
    let line = |o: &mut String, name: &str, claim: f64, cells: Vec<(String, Option<f64>)>| {
        let _ = write!(o, "{:<24}{:>12}", name, claim);
        for (text, v) in cells {
            let _ = write!(o, " | {:>16} {:>9}", text, rel(v, claim));
        }
        o.push('\n');
    };
    for (i, (name, claim, get, prec)) in rows.iter().enumerate() {
        let cells = cols
            .iter()
            .map(|(_, p)| (opt(get(p), *prec), get(p)))
            .collect();
        line(&mut o, name, *claim, cells);
        if i == 0 {
            let cells = cols.iter().map(|(_, p)| step_out_cell(p)).collect();
            line(&mut o, "step-out (Hz)", claims::STEP_OUT_HZ, cells);
        }
    }
    let _ = write!(o, "{:<24}{:>12}", "omega_0, omega_s", "-");
    for (_, p) in cols {
        let s = &p.summary;
        let so = s
            .step_out
            .map_or(format!("none<={:.1}", s.search_limit), |x| {
                format!("{:.3}", x.omega)
            });
        let _ = write!(o, " | {:>26}", format!("{} , {}", opt(s.omega_0, 4), so));
    }
    o.push('\n');
    let _ = write!(o, "{:<24}{:>12}", "omega_v, omega_z", "-");
    for (_, p) in cols {
        let s = &p.summary;
        let _ = write!(
            o,
            " | {:>26}",
            format!("{} , {}", opt(s.omega_v, 4), opt(s.omega_z, 4))
        );
    }
    o.push('\n');
    let _ = write!(o, "{:<24}{:>12}", "V_max t_m/l1, pitch/l1", "-");
    for (_, p) in cols {
        let s = &p.summary;
        let _ = write!(
            o,
            " | {:>26}",
            format!("{} , {}", opt(s.v_max, 4), opt(s.pitch_max, 4))
        );
    }
    o.push('\n');
    o
}

/// The extra (non-picture) files `nanoswim paper` writes to its directory.
pub const TABLE_FILES: [&str; 6] = [
    "paper.txt",
    "paper.json",
    "branches_physical_first-principles.csv",
    "branches_physical_paper-printed.csv",
    "branches_simplified_first-principles.csv",
    "branches_simplified_paper-printed.csv",
];

/// `paper.json`: the paper's claims and, per block (`nominal_physical`:
/// spheroid drag; `simplified`: the paper's simplified model at the nominal
/// `alpha`, in the nominal units) and model variant, the
/// [`super::json::physical_json`] record (`physical`) and the nondimensional
/// [`super::json::summary_json`] record (`summary`).
pub fn paper_json(
    physical: &[PhysicalSummary],
    simplified: &[PhysicalSummary],
) -> serde_json::Value {
    let block = |list: &[PhysicalSummary]| {
        let mut m = serde_json::Map::new();
        for p in list {
            m.insert(p.summary.model.name().to_string(), serde_json::json!({ "physical": super::json::physical_json(p), "summary": super::json::summary_json(&p.summary) }));
        }
        serde_json::Value::Object(m)
    };
    serde_json::json!({
        "claims": {
            "f_0_hz": claims::F_0_HZ, "step_out_hz": claims::STEP_OUT_HZ, "v_max_um_s": claims::V_MAX_UM_S,
            "f_v_hz": claims::F_V_HZ, "pitch_max_um": claims::PITCH_MAX_UM, "f_z_hz": claims::F_Z_HZ
        },
        "nominal_physical": block(physical),
        "simplified": block(simplified),
    })
}

/// Everything `nanoswim paper` computes.
pub struct PaperRun {
    /// Nominal physical parameters (spheroid drag), per variant.
    pub physical: Vec<PhysicalSummary>,
    /// Simplified model (slender links, `eta = 1`) at the nominal `alpha`,
    /// in the nominal units, per variant.
    pub simplified: Vec<PhysicalSummary>,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// The summaries behind the headline table: the nominal physical swimmer
/// (spheroid drag) and the paper's simplified model at the nominal `alpha`
/// (same `t_m`), one per [`ModelVariant::ALL`] each; the step-out search
/// covers 1.5 times the paper's claimed step-out.
pub fn headline(
    res: &Resolution,
    progress: &mut dyn FnMut(&str),
) -> Result<(Vec<PhysicalSummary>, Vec<PhysicalSummary>), ReportError> {
    let pp = PhysicalParams::paper_nominal();
    let units = pp.units()?;
    // the step-out search covers the paper's claim with a margin
    let omega_max = res
        .diagram
        .omega_max
        .max(units.omega(1.5 * claims::STEP_OUT_HZ));
    let res = &res.clone().with_omega_max(omega_max);
    let mut physical = Vec::new();
    let mut simplified = Vec::new();
    for v in ModelVariant::ALL {
        progress(&format!(
            "[paper] nominal physical parameters, {}: continuing tumbling and helical branches ...",
            v.name()
        ));
        physical.push(summarize_physical(&pp, v, res)?);
    }
    for v in ModelVariant::ALL {
        progress(&format!(
            "[paper] simplified model at alpha = {:.4}, {} ...",
            pp.alpha(),
            v.name()
        ));
        let sw = simplified_swimmer(pp.alpha(), v)?;
        let summary = summarize(&sw, res)?;
        simplified.push(PhysicalSummary {
            physical: pp,
            units,
            summary,
        });
    }
    Ok((physical, simplified))
}

/// Run the whole paper report: compute, print the tables on `out`, write the
/// figures and tables to `dir`; `progress` receives a message before each step.
///
/// The step-out search runs up to `res.diagram.omega_max` or 1.5 times the
/// paper's step-out frequency in the nominal units, whichever is larger.
pub fn run(
    dir: &Path,
    res: &Resolution,
    out: &mut dyn Write,
    progress: &mut dyn FnMut(&str),
) -> Result<PaperRun, ReportError> {
    let pp = PhysicalParams::paper_nominal();
    let units = pp.units()?;
    let io = |e: std::io::Error| ReportError::Io {
        path: PathBuf::from("<stdout>"),
        source: e,
    };
    let (physical, simplified) = headline(res, progress)?;
    let mut text = String::new();
    let _ = writeln!(text, "nanoswim paper: nominal parameters k = {:e} N m, b = {} T, M = 9000 A/m, l1 = l2 = {:.2} um, r = {:.2} um, mu = {} Pa s", pp.k, pp.b, pp.l1 * 1e6, pp.radius1 * 1e6, pp.mu);
    let _ = writeln!(text, "\n(1) physical parameters (prolate-spheroid drag via PhysicalParams::to_params), t_m from the head's drag:");
    let cols: Vec<(String, &PhysicalSummary)> = physical
        .iter()
        .map(|p| (p.summary.model.name().to_string(), p))
        .collect();
    let _ = write!(text, "{}", comparison_table(&cols));
    let _ = writeln!(text, "\n(2) the paper's simplified model (slender links c_n = 2 c_t, eta = 1) at the nominal alpha, same t_m:");
    let cols: Vec<(String, &PhysicalSummary)> = simplified
        .iter()
        .map(|p| (p.summary.model.name().to_string(), p))
        .collect();
    let _ = write!(text, "{}", comparison_table(&cols));
    if let Some(w0) = simplified.first().and_then(|p| p.summary.omega_0) {
        let t = w0 / (2.0 * std::f64::consts::PI * claims::F_0_HZ);
        let _ = writeln!(
            text,
            "    (reading aid: the t_m that maps this omega_0 onto the paper's {} Hz is {:.5} s, {:.2} x the nominal t_m; frequencies scale as 1/t_m, speeds as 1/t_m, pitch not at all)",
            claims::F_0_HZ,
            t,
            t / units.t_m
        );
    }
    let mut notes = Vec::new();
    for (block, list) in [("(1)", &physical), ("(2)", &simplified)] {
        for p in list.iter() {
            for n in &p.summary.notes {
                notes.push(format!("{block} {}: {n}", p.summary.model.name()));
            }
        }
    }
    if !notes.is_empty() {
        let _ = writeln!(text, "\nnotes:");
        for n in notes {
            let _ = writeln!(text, "  {n}");
        }
    }
    out.write_all(text.as_bytes()).map_err(io)?;
    let mut files = super::figures::write_all(dir, &physical, &simplified, res, progress)?;
    progress("[paper] design maps (paper-printed model): speed and pitch over (f, eta), (f, h), (f, k), (omega, eta); speed and pitch against eta");
    files.extend(super::maps::write_maps(dir, ModelVariant::PaperPrinted, super::maps::PAPER_MAP_N)?);
    progress("[paper] tables: paper.txt, paper.json, branches_*.csv");
    let mut put = |name: &str, content: &str| -> Result<(), ReportError> {
        let path = dir.join(name);
        std::fs::write(&path, content).map_err(|source| ReportError::Io {
            path: path.clone(),
            source,
        })?;
        files.push(path);
        Ok(())
    };
    put("paper.txt", &text)?;
    put(
        "paper.json",
        &format!("{:#}\n", paper_json(&physical, &simplified)),
    )?;
    for (block, list) in [("physical", &physical), ("simplified", &simplified)] {
        for p in list.iter() {
            put(
                &format!("branches_{block}_{}.csv", p.summary.model.name()),
                &super::csv::summary_csv(&p.summary),
            )?;
        }
    }
    writeln!(out, "\nwrote {} files to {}", files.len(), dir.display()).map_err(io)?;
    Ok(PaperRun {
        physical,
        simplified,
        files,
    })
}

/// A human-readable block of one simulation ([`crate::simulate::simulate`]).
pub fn simulation_text(r: &crate::simulate::SimulationReport) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "f = {} Hz (omega = {}): {}{}",
        short(r.f_hz),
        num(r.omega, 5),
        r.regime.name(),
        if r.settled { "" } else { " (not settled)" }
    );
    let _ = writeln!(
        o,
        "  V_z = {} um/s   slip = {} Hz",
        num(r.vz_um_s, 4),
        num(r.slip_hz, 4)
    );
    let _ = writeln!(
        o,
        "  delta = {} rad   theta = {} rad   beta = {}",
        num(r.delta, 5),
        num(r.theta, 5),
        opt(r.beta, 5)
    );
    o
}

/// What `nanoswim orbit` prints: the kind of motion, and for a computed
/// orbit its period, slips, mean `V_z` and multipliers (physical units when
/// `units` is given).
pub fn orbit_text(omega: f64, units: Option<&crate::model::Units>, m: &crate::analysis::AsynchronousMotion) -> String {
    let mut o = String::new();
    match units {
        Some(u) => {
            let _ = writeln!(o, "f = {} Hz (omega = {}): {}", short(u.hz(omega)), num(omega, 5), m.kind.name());
        }
        None => {
            let _ = writeln!(o, "omega = {}: {}", num(omega, 5), m.kind.name());
        }
    }
    let _ = writeln!(o, "  {}", m.reason);
    if let Some(orb) = &m.orbit {
        match units {
            Some(u) => {
                let _ = writeln!(
                    o,
                    "  period = {} s   slips = {}   slip = {} Hz   mean V_z = {} um/s",
                    num(orb.period * u.t_m, 6),
                    orb.slips,
                    num(orb.slip_rate / u.t_m, 6),
                    num(u.um_per_s(orb.mean_vz), 6)
                );
            }
            None => {
                let _ = writeln!(o, "  period = {} t_m   slips = {}   mean V_z = {} l_1/t_m", num(orb.period, 6), orb.slips, num(orb.mean_vz, 6));
            }
        }
        let mults: Vec<String> = orb.multipliers.iter().map(|c| format!("{}{:+.6}i (|mu| = {})", num(c.re, 6), c.im, num(c.norm(), 6))).collect();
        let _ = writeln!(o, "  Floquet multipliers: {}   {}", mults.join(", "), if orb.stable { "stable" } else { "unstable" });
        let _ = writeln!(
            o,
            "  delta in [{}, {}] rad   theta in [{}, {}] rad",
            num(orb.delta_range.0, 5),
            num(orb.delta_range.1, 5),
            num(orb.theta_range.0, 5),
            num(orb.theta_range.1, 5)
        );
    }
    o
}

/// A table of a frequency sweep ([`crate::simulate::sweep()`]) and its
/// transitions: per frequency the regime, mean `V_z`, slip rate, their
/// estimated errors (`±`, [`crate::simulate::RunResult::uncertainty`]) and
/// whether the run settled.
pub fn sweep_text(sw: &crate::simulate::Sweep) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{:>10} {:>14} {:>12} {:>12} {:>10} {:>12} {:>8}",
        "f (Hz)", "regime", "V_z (um/s)", "±V_z (um/s)", "slip (Hz)", "±slip (Hz)", "settled"
    );
    for p in &sw.points {
        let _ = writeln!(
            o,
            "{:>10} {:>14} {:>12} {:>12} {:>10} {:>12} {:>8}",
            num(p.f_hz, 4),
            p.regime.name(),
            num(p.vz_um_s, 4),
            error_num(p.vz_uncertainty_um_s),
            num(p.slip_hz, 4),
            error_num(p.slip_uncertainty_hz),
            if p.settled { "yes" } else { "no" }
        );
    }
    for t in &sw.transitions {
        let _ = writeln!(
            o,
            "transition {} -> {} at {} Hz (bracket {} .. {})",
            t.from.name(),
            t.to.name(),
            num(t.f_hz, 3),
            num(t.bracket.0, 3),
            num(t.bracket.1, 3)
        );
    }
    o
}
