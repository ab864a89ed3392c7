//! `nanoswim`: the command-line front door of the crate (see `nanoswim --help`).
//!
//! Commands: `paper`, `summary`, `physical`, `branch`, `curve` (continuation and
//! closed forms), `orbit`, `orbits` (periodic orbits after step-out) and
//! `simulate`, `sweep` (time integration). Every number
//! comes from the library (`nanoswim::analysis`, `nanoswim::branches`,
//! `nanoswim::simulate`), every table, record and picture from
//! `nanoswim::report`. Bad arguments give a one-line error and exit code 2;
//! a failed computation, or a failed write to standard output, exits with
//! code 1; a closed pipe (`nanoswim ... | head -1`) ends quietly with code 0.

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand};
use nanoswim::model::physical::Magnetism;
use nanoswim::model::{ModelVariant, Params, PhysicalParams, Swimmer};
use nanoswim::report::{self, Resolution};
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(name = "nanoswim", version, about = "Two-link magnetic nano-swimmer: bifurcations, step-out, speed and pitch", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The paper's numbers beside the paper's claims, and its figures (SVG + PNG) in --out.
    Paper {
        /// Output directory for the pictures.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Samples per closed-form curve in the figures (fewer: faster).
        #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(10..=5000), allow_negative_numbers = true)]
        samples: u32,
    },
    /// Key numbers of one dimensionless parameter set.
    Summary {
        #[command(flatten)]
        dimless: Dimless,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Key numbers from physical parameters (defaults: the paper's nominal set), in Hz, um/s, um.
    Physical {
        #[command(flatten)]
        phys: Physical,
        #[command(flatten)]
        search: Search,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Also write every continued point as CSV (same columns as `branch`; "-": standard output).
        #[arg(long)]
        csv: Option<PathBuf>,
    },
    /// Every continued point as CSV: the bifurcation diagram (h = 0) or the helical families (h != 0).
    Branch {
        #[command(flatten)]
        dimless: Dimless,
        /// Output CSV file ("-" for standard output).
        #[arg(long)]
        csv: PathBuf,
    },
    /// Time integration at one field frequency (physical parameters): regime, V_z, slip.
    Simulate {
        /// Field frequency f (Hz, > 0).
        #[arg(long, value_parser = positive, allow_hyphen_values = true)]
        f_hz: f64,
        #[command(flatten)]
        phys: Physical,
        #[command(flatten)]
        window: Window,
        /// Print one JSON object (keys regime, vz_um_s, slip_hz, delta, theta, beta, settled, vz_uncertainty_um_s, slip_uncertainty_hz).
        #[arg(long)]
        json: bool,
    },
    /// A curve of bifurcations in two parameters: omega_0 or the step-out against a model parameter.
    Curve(CurveArgs),
    /// A design map of the nominal physical swimmer: speed or pitch on the stable synchronous branch over
    /// (f, eta), (f, h) or (f, k); its grid, its boundaries and its optimum in one CSV (column `row`:
    /// grid, boundary, optimum); figures in --out.
    Map(MapArgs),
    /// The motion after step-out at one frequency: the periodic orbit in the frame rotating with the field (period, slips, mean V_z, Floquet multipliers), found from a time integration and corrected by collocation.
    Orbit {
        #[command(flatten)]
        at: OrbitArgs,
        /// Print one JSON object (keys omega or f_hz, kind, period or period_s, slips, slip_hz, mean_vz or mean_vz_um_s, floquet, stable, delta_range, theta_range).
        #[arg(long)]
        json: bool,
    },
    /// The family of orbits through the orbit at one frequency, continued in frequency both ways, as CSV (one row per orbit; bifurcations of cycles as rows with an event).
    Orbits {
        #[command(flatten)]
        at: OrbitArgs,
        /// Lower end of the frequency range (the unit of the selection: Hz with --f-hz, omega with --omega).
        #[arg(long, value_parser = positive, allow_hyphen_values = true)]
        from: f64,
        /// Upper end of the frequency range (> from).
        #[arg(long, value_parser = positive, allow_hyphen_values = true)]
        to: f64,
        /// Largest number of continuation steps in each direction.
        #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u32).range(1..=100000), allow_negative_numbers = true)]
        max_steps: u32,
        /// Output CSV file ("-": standard output).
        #[arg(long)]
        csv: PathBuf,
    },
    /// Time integration over a range of frequencies (in parallel), regime transitions by bisection.
    Sweep {
        /// Lowest frequency (Hz, > 0).
        #[arg(long, value_parser = positive, allow_hyphen_values = true)]
        f_min: f64,
        /// Highest frequency (Hz, > f-min).
        #[arg(long, value_parser = positive, allow_hyphen_values = true)]
        f_max: f64,
        /// Number of frequencies (2 to 10000).
        #[arg(long, value_parser = clap::value_parser!(u32).range(2..=10000), allow_negative_numbers = true)]
        n: u32,
        /// Bisection tolerance of the transitions (Hz).
        #[arg(long, default_value_t = 0.1, value_parser = positive, allow_hyphen_values = true)]
        tol_hz: f64,
        #[command(flatten)]
        phys: Physical,
        /// Write one row per frequency as CSV ("-": standard output).
        #[arg(long)]
        csv: Option<PathBuf>,
    },
}

/// Where `nanoswim orbit` and `orbits` look: a physical frequency (with the
/// physical flags of `simulate`) or a dimensionless one (with --alpha).
#[derive(Args, Debug, Clone)]
struct OrbitArgs {
    /// Field frequency f (Hz) at the physical parameters.
    #[arg(long, value_parser = positive, allow_hyphen_values = true, conflicts_with_all = ["omega", "alpha", "eta"], required_unless_present = "omega")]
    f_hz: Option<f64>,
    /// Dimensionless field frequency omega = Omega t_m (needs --alpha; of the physical flags only --h and --model apply).
    #[arg(long, value_parser = positive, allow_hyphen_values = true, requires = "alpha")]
    omega: Option<f64>,
    /// Stiffness alpha = k/(b m) (> 0), with --omega.
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    alpha: Option<f64>,
    /// Tail-to-head length ratio eta = l2/l1 (slender links), with --omega [default: 1].
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    eta: Option<f64>,
    #[command(flatten)]
    phys: Physical,
    /// Transient integrated before the orbit search (t_m).
    #[arg(long, default_value_t = nanoswim::analysis::AsynchronousSettings::default().transient, value_parser = non_negative, allow_hyphen_values = true)]
    transient: f64,
    /// Longest time searched for a closing stretch after the transient (t_m).
    #[arg(long, default_value_t = nanoswim::analysis::AsynchronousSettings::default().max_window, value_parser = positive, allow_hyphen_values = true)]
    window: f64,
    /// Largest number of slips (or oscillations) per period searched.
    #[arg(long, default_value_t = nanoswim::analysis::AsynchronousSettings::default().max_slips, value_parser = clap::value_parser!(u32).range(1..=1000), allow_negative_numbers = true)]
    max_slips: u32,
    /// Mesh intervals of the collocation (NTST; NCOL = 4).
    #[arg(long, default_value_t = nanoswim::analysis::AsynchronousSettings::default().orbit.ntst as u32, value_parser = clap::value_parser!(u32).range(4..=2000), allow_negative_numbers = true)]
    ntst: u32,
}

/// The swimmer, its units (physical selection) and `omega` of an orbit selection.
fn orbit_swimmer(a: &OrbitArgs) -> Result<(Swimmer, Option<nanoswim::model::Units>, f64), String> {
    match (a.f_hz, a.omega, a.alpha) {
        (Some(f), _, _) => {
            let pp = a.phys.params();
            let units = pp.units().map_err(|e| format!("invalid parameters: {e}"))?;
            let p = pp.to_params(f).map_err(|e| format!("invalid parameters: {e}"))?;
            let sw = Swimmer::new(p, a.phys.model).map_err(|e| format!("invalid parameters: {e}"))?;
            Ok((sw, Some(units), p.omega))
        }
        (None, Some(w), Some(alpha)) => {
            let p = Params::slender(alpha, w, a.eta.unwrap_or(1.0), a.phys.h).map_err(|e| format!("invalid parameters: {e}"))?;
            let sw = Swimmer::new(p, a.phys.model).map_err(|e| format!("invalid parameters: {e}"))?;
            Ok((sw, None, w))
        }
        _ => Err("give --f-hz F, or --omega W with --alpha A".into()),
    }
}

fn orbit_settings(a: &OrbitArgs) -> nanoswim::analysis::AsynchronousSettings {
    let mut s = nanoswim::analysis::AsynchronousSettings { transient: a.transient, max_window: a.window, max_slips: a.max_slips, ..Default::default() };
    s.orbit.ntst = a.ntst as usize;
    s
}

fn orbit(a: OrbitArgs, json: bool) -> Result<(), Failure> {
    let (sw, units, omega) = orbit_swimmer(&a)?;
    let m = nanoswim::analysis::asynchronous_motion(&sw, &orbit_settings(&a)).map_err(|e| analysis_failed(&sw, e))?;
    if json {
        let v = match (&units, a.f_hz) {
            (Some(u), Some(f)) => report::json::orbit_physical_json(f, u, omega, &m),
            _ => report::json::orbit_json(omega, &m),
        };
        emit(&format!("{v}\n"))
    } else {
        emit(&report::paper::orbit_text(omega, units.as_ref(), &m))
    }
}

fn orbits(a: OrbitArgs, from: f64, to: f64, max_steps: u32, csv: PathBuf) -> Result<(), Failure> {
    use nanoswim::analysis::orbit::{continue_orbit_family, summarize};
    use nanoswim::continuation::Direction;
    if from >= to {
        return Err(format!("--from {from} must be < --to {to}").into());
    }
    let (sw, units, omega) = orbit_swimmer(&a)?;
    let to_omega = |v: f64| units.map_or(v, |u| u.omega(v));
    let (w_lo, w_hi) = (to_omega(from), to_omega(to));
    if !(omega >= w_lo && omega <= w_hi) {
        return Err(format!("the start frequency lies outside [--from, --to] = [{from}, {to}]").into());
    }
    let m = nanoswim::analysis::asynchronous_motion(&sw, &orbit_settings(&a)).map_err(|e| analysis_failed(&sw, e))?;
    let Some(start) = m.orbit else {
        return Err(format!("no orbit to continue at the start frequency: {}", m.reason).into());
    };
    let mut rows = Vec::new();
    for (k, dir) in [Direction::Backward, Direction::Forward].into_iter().enumerate() {
        let s = nanoswim::continuation::periodic::OrbitSettings {
            ntst: a.ntst as usize,
            ncol: 4,
            ds: 0.01,
            ds_max: 0.2,
            max_steps: max_steps as usize,
            p_min: w_lo,
            p_max: w_hi,
            direction: dir,
            ..Default::default()
        };
        let fam = continue_orbit_family(&sw, &start, s).map_err(|e| analysis_failed(&sw, e))?;
        let mut part = Vec::new();
        for (i, o) in fam.orbits.into_iter().enumerate() {
            if k == 1 && i == 0 {
                continue; // the start, already written
            }
            part.push((o, ""));
            for b in fam.bifurcations.iter().filter(|b| b.step == i) {
                let name = match b.kind {
                    nanoswim::continuation::periodic::CycleBifurcationKind::Fold => "fold",
                    nanoswim::continuation::periodic::CycleBifurcationKind::PeriodDoubling => "period-doubling",
                    nanoswim::continuation::periodic::CycleBifurcationKind::NeimarkSacker => "neimark-sacker",
                };
                part.push((summarize(&sw, &start.chart, &b.orbit).map_err(|e| analysis_failed(&sw, e))?, name));
            }
        }
        if k == 0 {
            part.reverse();
        }
        rows.extend(part);
        if let nanoswim::continuation::periodic::OrbitStopReason::Error(e) = &fam.stop {
            eprintln!("note: the {} continuation stopped: {e}", if k == 0 { "downward" } else { "upward" });
        }
    }
    write_out(&csv, &report::csv::orbit_family_csv(&rows, units.as_ref()))
}

/// The averaging window of `simulate`.
#[derive(Args, Debug, Clone)]
struct Window {
    /// Shortest analysis window (t_m); asynchronous motion is averaged over further windows until its means converge.
    #[arg(long, default_value_t = nanoswim::simulate::RunSettings::default().window_time, value_parser = positive, allow_hyphen_values = true)]
    window: f64,
    /// Longest run, transient included (t_m).
    #[arg(long, default_value_t = nanoswim::simulate::RunSettings::default().max_time, value_parser = positive, allow_hyphen_values = true)]
    max_time: f64,
    /// Relative convergence of the asynchronous means of V_z and slip (between the two halves of the windows).
    #[arg(long, default_value_t = nanoswim::simulate::RunSettings::default().mean_tol, value_parser = positive, allow_hyphen_values = true)]
    mean_tol: f64,
}

/// Which curve `nanoswim curve` continues.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum CurveWhat {
    /// The tumbling-to-helical pitchfork omega_0.
    Omega0,
    /// The step-out (Hopf or fold) of the stable helical branch.
    StepOut,
    /// The fold of cycles of the orbits born at a hard (subcritical) Hopf step-out (--param alpha only).
    CycleFold,
}

/// The vertical axis of `nanoswim map`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum MapY {
    /// Tail-to-head length ratio eta = l2 / l1 (the tail's length changes; spheroid drag).
    Eta,
    /// Axial field component h (over the rotating amplitude b), >= 0.
    H,
    /// Joint stiffness k in N m.
    K,
}

/// The quantity of `nanoswim map`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum MapQuantity {
    /// |V_z| in um/s.
    Speed,
    /// |Delta z| in um per field turn.
    Pitch,
}

/// Arguments of `nanoswim map`.
#[derive(Args, Debug)]
struct MapArgs {
    /// The parameter on the vertical axis.
    #[arg(long = "y", value_enum)]
    y: MapY,
    /// The quantity mapped.
    #[arg(long, value_enum, default_value = "speed")]
    quantity: MapQuantity,
    /// Lowest field frequency (Hz, > 0).
    #[arg(long, default_value_t = 0.25, allow_negative_numbers = true)]
    f_min: f64,
    /// Highest field frequency (Hz, > f-min).
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    f_max: f64,
    /// Lower end of the parameter (default: eta 0.25, h 0, k 1e-17 N m).
    #[arg(long, allow_negative_numbers = true)]
    y_min: Option<f64>,
    /// Upper end of the parameter (default: eta 3, h 1, k 8e-17 N m).
    #[arg(long, allow_negative_numbers = true)]
    y_max: Option<f64>,
    /// Grid points per axis (>= 2).
    #[arg(long, default_value_t = 40, allow_negative_numbers = true)]
    n: i64,
    /// Model variant.
    #[arg(long, default_value = "first-principles", value_parser = model_parser())]
    model: ModelVariant,
    /// The CSV ("-": standard output): header `row,f_hz,y,value,branch,delta`; `row` is `grid` (one per
    /// grid point, `value` empty and `branch` `none` where no stable synchronous state exists),
    /// `boundary` (the points of each continued boundary curve, `branch` its name and type, e.g.
    /// `step-out fold`), or `optimum` (the design optimum over the map's range: eta and k only).
    /// y is in SI units (k in N m).
    #[arg(long)]
    csv: PathBuf,
    /// Also draw the map as map_<quantity>_<y>.svg/.png in DIR.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn run_map(a: MapArgs) -> Result<(), Failure> {
    use nanoswim::analysis::{design_map, design_optimum, MapAxis, MapSettings};
    use nanoswim::branches::Quantity;
    let axis = match a.y {
        MapY::Eta => MapAxis::Eta,
        MapY::H => MapAxis::H,
        MapY::K => MapAxis::K,
    };
    let q = match a.quantity {
        MapQuantity::Speed => Quantity::Speed,
        MapQuantity::Pitch => Quantity::Pitch,
    };
    if a.n < 2 || a.n > 2000 {
        return Err(format!("--n {}: need 2 <= n <= 2000", a.n).into());
    }
    let pp = nanoswim::model::PhysicalParams::paper_nominal();
    let mut s = MapSettings::paper(axis, a.n as usize, a.model);
    s.f_hz = (a.f_min, a.f_max);
    s.y = (a.y_min.unwrap_or(s.y.0), a.y_max.unwrap_or(s.y.1));
    if a.f_min.partial_cmp(&a.f_max) != Some(std::cmp::Ordering::Less) {
        return Err(format!("--f-min {} --f-max {}: need f-min < f-max", a.f_min, a.f_max).into());
    }
    if s.y.0.partial_cmp(&s.y.1) != Some(std::cmp::Ordering::Less) {
        return Err(format!("--y-min {} --y-max {}: need y-min < y-max", s.y.0, s.y.1).into());
    }
    s.validate(&pp).map_err(|e| format!("invalid map range: {e}"))?;
    let m = design_map(&pp, &s).map_err(|e| format!("map failed: {e}"))?;
    let optimum = if axis == MapAxis::H { None } else { design_optimum(&pp, a.model, axis, q, s.y, 25).ok() };
    let mut t = String::from("row,f_hz,y,value,branch,delta\n");
    let nf = m.f_hz.len();
    for (k, c) in m.cells.iter().enumerate() {
        let (f, y) = (m.f_hz[k % nf], m.y[k / nf]);
        match c {
            Some(c) => t.push_str(&format!("grid,{f},{y},{},{},{}\n", c.value(q), c.branch_name(), c.point.delta)),
            None => t.push_str(&format!("grid,{f},{y},,none,\n")),
        }
    }
    for b in &m.boundaries {
        for (f, y) in &b.points {
            t.push_str(&format!("boundary,{f},{y},,{} {},\n", b.name, b.kind));
        }
    }
    if let Some(o) = &optimum {
        t.push_str(&format!("optimum,{},{},{},{{1+}},\n", o.best.f_hz, o.best.y, o.best.value));
    }
    write_out(&a.csv, &t)?;
    notes(&m.notes);
    if let Some(dir) = &a.out {
        let h = nanoswim::report::maps::map_heatmap(&m, q, a.model.name());
        let qn = if q == Quantity::Speed { "speed" } else { "pitch" };
        h.save(dir, &format!("map_{qn}_{}", axis.name())).map_err(|e| format!("plot: {e}"))?;
    }
    let unit = if q == Quantity::Speed { "um/s" } else { "um" };
    let filled = m.cells.iter().filter(|c| c.is_some()).count();
    let mut text = format!("map of {} over (f, {}) ({}): {} x {} grid, {filled} points with a stable synchronous state\n", if q == Quantity::Speed { "speed" } else { "pitch" }, axis.name(), a.model.name(), nf, m.y.len());
    for b in &m.boundaries {
        text.push_str(&format!("boundary {} ({}): {} points\n", b.name, b.kind, b.points.len()));
    }
    match &optimum {
        Some(o) => text.push_str(&format!(
            "optimum: {} = {:.6e}, f = {:.6} Hz, {} = {:.6} {unit} ({})\n",
            axis.name(),
            o.best.y,
            o.best.f_hz,
            if q == Quantity::Speed { "|V_z|" } else { "|Delta z|" },
            o.best.value,
            if o.interior { "interior maximum" } else { "at the end of the stable range" }
        )),
        None if axis == MapAxis::H => text.push_str("optimum: computed for eta and k (closed-form branch at h = 0)\n"),
        None => text.push_str("optimum: none (no stable maximum in the range)\n"),
    }
    if a.csv.as_os_str() == "-" {
        eprint!("{text}");
        Ok(())
    } else {
        emit(&text)
    }
}

/// Arguments of `nanoswim curve`.
#[derive(Args, Debug)]
struct CurveArgs {
    /// omega0 or step-out.
    #[arg(value_enum)]
    what: CurveWhat,
    /// The parameter along the curve: alpha (joint stiffness over magnetic torque), eta (tail-to-head
    /// length ratio, slender links), h (axial field; omega0 gives the folds of the conic families),
    /// k (joint stiffness in N m) or b (field amplitude in T) of the nominal physical swimmer (step-out, in Hz),
    /// or drag (step-out: s in [0, 1] blends the slender drag into the nominal spheroid drag at fixed alpha,
    /// default the nominal alpha; both the Hopf curve from s = 0 and the fold curve from s = 1),
    /// or a3 (step-out: t in [0, 1] blends the first-principles a_3 (t = 0) into the printed one (t = 1);
    /// the printed model's Hopf step-out continued from t = 1, slender links, default alpha 0.4).
    #[arg(long, default_value = "alpha")]
    param: String,
    /// Lower end of the parameter range (> 0; h: >= 0, omega0 > 0).
    #[arg(long, allow_negative_numbers = true)]
    from: f64,
    /// Upper end of the parameter range (> from).
    #[arg(long, allow_negative_numbers = true)]
    to: f64,
    /// Values at which a point is placed exactly (comma-separated, within [from, to]).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    at: Vec<f64>,
    /// Model variant.
    #[arg(long, default_value = "first-principles", value_parser = model_parser())]
    model: ModelVariant,
    /// --param alpha: the value where the step-out curve is started (default: the first --at value, else
    /// the geometric mean of the range); --param eta or h: the fixed alpha (default 1).
    #[arg(long, allow_negative_numbers = true)]
    alpha: Option<f64>,
    /// --param eta or h: the value where the step-out curve is started (default: the first --at value,
    /// else the middle of the range).
    #[arg(long, allow_negative_numbers = true)]
    start: Option<f64>,
    /// Tail-to-head length ratio (> 0; replaced by the parameter for --param eta).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    eta: f64,
    /// Axial field component (0: planar field; replaced by the parameter for --param h).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    h: f64,
    /// --param eta: the physical swimmer at the paper's nominal SI parameters (spheroid drag, the tail's
    /// length l2 = eta l1 varied), frequencies also in Hz; without it the simplified swimmer (slender links).
    #[arg(long)]
    physical: bool,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Write the points as CSV ("-": standard output).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Also draw the curves (omega, or f in Hz, against the parameter) as curve_<what>_<param>.svg/.png in DIR.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn curve_point_json(p: &nanoswim::analysis::SwimmerCurvePoint, f_hz: Option<f64>) -> serde_json::Value {
    let mut o = serde_json::json!({ "value": p.value, "omega": p.omega, "delta": p.delta, "type": p.kind });
    if let Some(l1) = p.l1 {
        o["l1"] = serde_json::json!(l1);
    }
    if let Some(im) = p.imag {
        o["imag"] = serde_json::json!(im);
    }
    if let Some(f) = f_hz {
        o["f_hz"] = serde_json::json!(f);
    }
    o
}

/// One continued curve with the Hz of its points where the parameter is physical.
struct CurveOut {
    curve: nanoswim::analysis::SwimmerCurve,
    f_hz: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

fn curve_check_range(a: &CurveArgs) -> Result<(), Failure> {
    let positive = (a.param != "h" || a.what == CurveWhat::Omega0) && a.param != "drag" && a.param != "a3";
    if !(a.from.is_finite() && a.to.is_finite()) || (positive && a.from <= 0.0) || a.from < 0.0 {
        let dom = if positive { "> 0" } else { ">= 0" };
        return Err(format!("--from {} --to {}: {} must be finite and {dom}", a.from, a.to, a.param).into());
    }
    if a.from >= a.to {
        return Err(format!("--from {} must be < --to {}", a.from, a.to).into());
    }
    if let Some(v) = a.at.iter().chain(a.start.iter()).find(|v| !(**v >= a.from && **v <= a.to)) {
        return Err(format!("--at/--start {v} lies outside [{}, {}]", a.from, a.to).into());
    }
    Ok(())
}

fn curve_compute(a: &CurveArgs) -> Result<Vec<CurveOut>, Failure> {
    use nanoswim::analysis::{conic_fold_curves, omega0_curve, physical_step_out_curve, step_out_curve, ConicSettings, CurveParam, PhysicalParam, SwimmerCurveSettings};
    let err = |e: nanoswim::analysis::AnalysisError| Failure::from(e.to_string());
    let physical = match a.param.as_str() {
        "k" => Some(PhysicalParam::K),
        "b" => Some(PhysicalParam::B),
        "eta" if a.physical => Some(PhysicalParam::Eta),
        _ => None,
    };
    if a.physical && physical.is_none() {
        return Err(format!("--physical: only with --param eta (k and b are physical already; got --param {})", a.param).into());
    }
    if let Some(pp) = physical {
        if a.what == CurveWhat::Omega0 {
            return Err(format!("--param {}: physical curves are step-out curves (use --param alpha or eta for omega0)", a.param).into());
        }
        let nominal = nanoswim::model::PhysicalParams::paper_nominal();
        let c = physical_step_out_curve(&nominal, a.model, pp, a.from, a.to, &a.at).map_err(err)?;
        return Ok(vec![CurveOut { curve: c.curve, f_hz: Some((c.f_hz, c.at_f_hz, c.special_f_hz)) }]);
    }
    if a.param == "drag" {
        if a.what == CurveWhat::Omega0 || a.from != 0.0 || a.to != 1.0 {
            return Err("--param drag: a step-out homotopy over --from 0 --to 1".to_string().into());
        }
        let nominal = nanoswim::model::PhysicalParams::paper_nominal();
        let target = nominal.to_params(1.0).map_err(|e| format!("invalid parameters: {e}"))?.drag;
        let p = Params::slender(a.alpha.unwrap_or(nominal.alpha()), 1.0, a.eta, a.h).map_err(|e| format!("invalid parameters: {e}"))?;
        let sw = Swimmer::new(p, a.model).map_err(|e| format!("invalid parameters: {e}"))?;
        let h = nanoswim::analysis::drag_homotopy(&sw, &target, &a.at, 500.0).map_err(err)?;
        return Ok(vec![CurveOut { curve: h.hopf, f_hz: None }, CurveOut { curve: h.fold, f_hz: None }]);
    }
    if a.param == "a3" {
        if a.what == CurveWhat::Omega0 || a.from != 0.0 || a.to != 1.0 {
            return Err("--param a3: a step-out homotopy over --from 0 --to 1".to_string().into());
        }
        let p = Params::slender(a.alpha.unwrap_or(0.4), 1.0, a.eta, a.h).map_err(|e| format!("invalid parameters: {e}"))?;
        let sw = Swimmer::new(p, ModelVariant::PaperPrinted).map_err(|e| format!("invalid parameters: {e}"))?;
        let c = nanoswim::analysis::a3_homotopy(&sw, &a.at, 500.0).map_err(err)?;
        return Ok(vec![CurveOut { curve: c, f_hz: None }]);
    }
    let param = match a.param.as_str() {
        "alpha" => CurveParam::Alpha,
        "eta" => CurveParam::Eta,
        "h" => CurveParam::H,
        other => return Err(format!("--param {other}: expected alpha, eta, h, k, b, drag or a3").into()),
    };
    let fixed_alpha = if param == CurveParam::Alpha { a.from } else { a.alpha.unwrap_or(1.0) };
    let p = Params::slender(fixed_alpha, 1.0, a.eta, a.h).map_err(|e| format!("invalid parameters: {e}"))?;
    let sw = Swimmer::new(p, a.model).map_err(|e| format!("invalid parameters: {e}"))?;
    let mut s = SwimmerCurveSettings::for_param(param, a.from, a.to);
    s.at = a.at.clone();
    let plain = |c| vec![CurveOut { curve: c, f_hz: None }];
    Ok(match (a.what, param) {
        (CurveWhat::Omega0, CurveParam::H) => conic_fold_curves(&sw, &ConicSettings::default(), &s).map_err(err)?.into_iter().map(|c| CurveOut { curve: c, f_hz: None }).collect(),
        (CurveWhat::Omega0, _) => plain(omega0_curve(&sw, &s).map_err(err)?),
        (CurveWhat::CycleFold, _) => return Err("cycle-fold: --param alpha only".to_string().into()),
        (CurveWhat::StepOut, _) => {
            let middle = if param == CurveParam::H { 0.5 * (a.from + a.to) } else { (a.from * a.to).sqrt() };
            let given = if param == CurveParam::Alpha { a.alpha.or(a.start) } else { a.start };
            let start = given.or_else(|| a.at.first().copied()).unwrap_or(middle);
            plain(step_out_curve(&sw, start, &s).map_err(err)?)
        }
    })
}

/// The curves as one chart: omega (or f in Hz) against the parameter, the
/// codimension-two points marked.
fn curve_plot(a: &CurveArgs, curves: &[CurveOut], dir: &std::path::Path) -> Result<(), Failure> {
    use nanoswim::plot::{Chart, Marker, MarkerShape, Series};
    let hz = curves.iter().all(|c| c.f_hz.is_some());
    let what = if a.what == CurveWhat::Omega0 { "omega0" } else { "step-out" };
    let y_label = if hz { "f (Hz)" } else { "ω = Ω t_m" };
    // the drag homotopy's abscissa is s in drag(s) = (1 - s) slender + s spheroid
    let x_label = match a.param.as_str() {
        "drag" => String::from("homotopy parameter s"),
        "a3" => String::from("homotopy parameter t"),
        _ => a.param.clone(),
    };
    let mut chart = Chart::new(format!("{what} curve over {} ({})", a.param, a.model.name()), x_label, y_label)
        .log_x(matches!(a.param.as_str(), "alpha" | "eta" | "k" | "b" | "drag" | "a3"));
    for (k, c) in curves.iter().enumerate() {
        let ys: Vec<f64> = match &c.f_hz {
            Some(f) => f.0.clone(),
            None => c.curve.points.iter().map(|p| p.omega).collect(),
        };
        let kind = c.curve.points.first().map(|p| p.kind).unwrap_or("curve");
        let pts: Vec<(f64, f64)> = c.curve.points.iter().zip(ys).map(|(p, y)| (p.value, y)).collect();
        let series = Series::new(format!("{kind} curve {}", k + 1), pts);
        chart = chart.with_series(if kind == "fold" { series.dashed() } else { series });
        for (i, sp) in c.curve.special.iter().enumerate() {
            let y = c.f_hz.as_ref().map_or(sp.omega, |f| f.2[i]);
            chart = chart.with_marker(Marker::new(sp.value, y).shape(MarkerShape::Square).label(sp.kind));
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    chart.save(dir, &format!("curve_{what}_{}", a.param)).map_err(|e| format!("plot: {e}"))?;
    Ok(())
}

/// `nanoswim curve cycle-fold --param alpha`: the fold-of-cycles curve
/// started at `--alpha` (default: the geometric mean of the range).
fn run_cycle_fold(a: &CurveArgs) -> Result<(), Failure> {
    use nanoswim::analysis::{cycle_fold_curve, CycleFoldSettings};
    if a.param != "alpha" {
        return Err(format!("--param {}: cycle-fold curves are continued in alpha", a.param).into());
    }
    let start = a.alpha.or(a.start).unwrap_or((a.from * a.to).sqrt());
    let p = Params::slender(start, 1.0, a.eta, a.h).map_err(|e| format!("invalid parameters: {e}"))?;
    let sw = Swimmer::new(p, a.model).map_err(|e| format!("invalid parameters: {e}"))?;
    let mut s = CycleFoldSettings::new(a.from, a.to);
    s.at = a.at.clone();
    let c = cycle_fold_curve(&sw, start, &s).map_err(|e| format!("cycle-fold: {e}"))?;
    let pt = |p: &nanoswim::analysis::CycleFoldPointSw| {
        serde_json::json!({ "value": p.alpha, "omega": p.omega, "period": p.period, "delta_min": p.delta_range.0, "delta_max": p.delta_range.1, "type": "cycle-fold" })
    };
    if let Some(path) = &a.csv {
        let mut t = String::from("value,omega,period,delta_min,delta_max\n");
        for p in &c.points {
            t.push_str(&format!("{},{},{},{},{}\n", p.alpha, p.omega, p.period, p.delta_range.0, p.delta_range.1));
        }
        write_out(path, &t)?;
    }
    if a.json {
        let o = serde_json::json!({
            "kind": "cycle-fold",
            "param": "alpha",
            "model": a.model.name(),
            "eta": a.eta,
            "h": a.h,
            "start": { "value": c.start_alpha, "omega": c.start_omega, "omega_s": c.omega_s },
            "points": c.points.iter().map(pt).collect::<Vec<_>>(),
            "at": c.at.iter().map(pt).collect::<Vec<_>>(),
            "end_reasons": [c.search_limit.0, c.search_limit.1],
        });
        println!("{o}");
    }
    Ok(())
}

fn run_curve(a: CurveArgs) -> Result<(), Failure> {
    curve_check_range(&a)?;
    if !(a.json || a.csv.is_some()) {
        return Err(Failure::from(String::from("give --json or --csv FILE")));
    }
    if a.what == CurveWhat::CycleFold {
        return run_cycle_fold(&a);
    }
    let curves = curve_compute(&a)?;
    if let Some(dir) = &a.out {
        curve_plot(&a, &curves, dir)?;
    }
    let hz = |c: &CurveOut, which: usize, i: usize| c.f_hz.as_ref().map(|f| [&f.0, &f.1, &f.2][which][i]);
    if let Some(path) = &a.csv {
        let mut t = String::from("value,omega,delta,type,l1,f_hz,curve\n");
        for (k, c) in curves.iter().enumerate() {
            for (i, p) in c.curve.points.iter().enumerate() {
                let f = hz(c, 0, i).map(|v| v.to_string()).unwrap_or_default();
                t.push_str(&format!("{},{},{},{},{},{f},{k}\n", p.value, p.omega, p.delta, p.kind, p.l1.map(|v| v.to_string()).unwrap_or_default()));
            }
        }
        write_out(path, &t)?;
    }
    if a.json {
        let tag = |mut v: serde_json::Value, k: usize| {
            if curves.len() > 1 {
                v["curve"] = serde_json::json!(k);
            }
            v
        };
        let mut points = Vec::new();
        let mut at = Vec::new();
        let mut special = Vec::new();
        let mut turns = Vec::new();
        for (k, c) in curves.iter().enumerate() {
            // located turns in the parameter (computed for the drag homotopy's Hopf curve)
            turns.extend(c.curve.turns.iter().map(|p| tag(serde_json::json!({ "value": p.value, "omega": p.omega, "delta": p.delta }), k)));
            points.extend(c.curve.points.iter().enumerate().map(|(i, p)| tag(curve_point_json(p, hz(c, 0, i)), k)));
            at.extend(c.curve.at.iter().enumerate().map(|(i, p)| tag(curve_point_json(p, hz(c, 1, i)), k)));
            special.extend(c.curve.special.iter().enumerate().map(|(i, p)| {
                let mut o = serde_json::json!({ "type": p.kind, "value": p.value, "omega": p.omega, "delta": p.delta });
                if let Some(f) = hz(c, 2, i) {
                    o["f_hz"] = serde_json::json!(f);
                }
                tag(o, k)
            }));
        }
        let mut o = serde_json::json!({
            "kind": curves[0].curve.kind,
            "param": a.param,
            // the a_3 homotopy starts from the printed model whatever --model says
            "model": if a.param == "a3" { ModelVariant::PaperPrinted.name() } else { a.model.name() },
            "eta": a.eta,
            "h": a.h,
            "curves": curves.len(),
            "points": points,
            "at": at,
            "special": special,
            "turns": turns,
        });
        if let Some((v, r)) = curves.iter().find_map(|c| c.curve.search_limit.clone()) {
            o["search_limit"] = serde_json::json!(v);
            o["reason"] = serde_json::json!(r);
        }
        emit(&format!("{o}\n"))?;
    }
    Ok(())
}


/// `--model`: the variant names, listed in the help and in the error.
fn model_parser() -> impl TypedValueParser<Value = ModelVariant> {
    PossibleValuesParser::new([ModelVariant::FirstPrinciples.name(), ModelVariant::PaperPrinted.name()])
        .try_map(|s| ModelVariant::from_name(&s).ok_or_else(|| format!("unknown model `{s}`")))
}

fn finite(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{s}` is not finite"))
    }
}

fn positive(s: &str) -> Result<f64, String> {
    let v = finite(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("`{s}` must be > 0"))
    }
}

fn non_negative(s: &str) -> Result<f64, String> {
    let v = finite(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("`{s}` must be >= 0"))
    }
}

/// Common options of the commands that run the step-out search.
#[derive(Args, Debug, Clone)]
struct Search {
    /// Continuation limit in omega = Omega t_m (for h != 0 it must exceed 2, where the helical families are started).
    #[arg(long, default_value_t = Resolution::default().diagram.omega_max, value_parser = positive, allow_hyphen_values = true)]
    omega_max: f64,
    /// Limit of the closed-form step-out search past the continuation, in omega (h = 0; at least --omega-max).
    #[arg(long, default_value_t = Resolution::default().diagram.search_max, value_parser = positive, allow_hyphen_values = true)]
    search_max: f64,
}

#[derive(Args, Debug, Clone)]
struct Dimless {
    /// Stiffness alpha = k/(b m) (> 0).
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    alpha: f64,
    /// Tail-to-head length ratio eta = l2/l1 (slender links).
    #[arg(long, default_value_t = 1.0, value_parser = positive, allow_hyphen_values = true)]
    eta: f64,
    /// Axial field component h (field b (cos, sin, h)).
    #[arg(long, default_value_t = 0.0, value_parser = finite, allow_hyphen_values = true)]
    h: f64,
    /// Model variant.
    #[arg(long, default_value = "first-principles", value_parser = model_parser())]
    model: ModelVariant,
    #[command(flatten)]
    search: Search,
}

/// Physical parameters; every default is the paper's nominal set
/// ([`PhysicalParams::paper_nominal`], checked by `tests/cli/cli_errors.rs`).
#[derive(Args, Debug, Clone)]
struct Physical {
    /// Joint stiffness k (N m / rad).
    #[arg(long, default_value = "3.25e-17", value_parser = non_negative, allow_hyphen_values = true)]
    k: f64,
    /// Field amplitude b (T).
    #[arg(long, default_value = "0.015", value_parser = positive, allow_hyphen_values = true)]
    b: f64,
    /// Head magnetisation M (A/m).
    #[arg(long, default_value = "9000", value_parser = positive, conflicts_with = "moment", allow_hyphen_values = true)]
    magnetization: f64,
    /// Head magnetic moment m (A m^2), instead of --magnetization [default: from --magnetization].
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    moment: Option<f64>,
    /// Head length l1 (m).
    #[arg(long, default_value = "7.2e-6", value_parser = positive, allow_hyphen_values = true)]
    l1: f64,
    /// Tail length l2 (m).
    #[arg(long, default_value = "7.2e-6", value_parser = positive, allow_hyphen_values = true)]
    l2: f64,
    /// Minor radius of both links (m).
    #[arg(long, default_value = "2e-7", value_parser = positive, allow_hyphen_values = true)]
    radius: f64,
    /// Viscosity mu (Pa s).
    #[arg(long, default_value = "0.0124", value_parser = positive, allow_hyphen_values = true)]
    mu: f64,
    /// Axial field component h (field b (cos, sin, h)).
    #[arg(long, default_value = "0", value_parser = finite, allow_hyphen_values = true)]
    h: f64,
    /// Model variant.
    #[arg(long, default_value = "first-principles", value_parser = model_parser())]
    model: ModelVariant,
}

impl Physical {
    fn params(&self) -> PhysicalParams {
        PhysicalParams {
            k: self.k,
            b: self.b,
            magnetism: match self.moment {
                Some(m) => Magnetism::Moment(m),
                None => Magnetism::Magnetization(self.magnetization),
            },
            l1: self.l1,
            l2: self.l2,
            radius1: self.radius,
            radius2: self.radius,
            mu: self.mu,
            h: self.h,
        }
    }
}

fn resolution(search: &Search) -> Resolution {
    let mut r = Resolution::default();
    r.diagram.omega_max = search.omega_max;
    r.diagram.search_max = search.search_max.max(search.omega_max);
    r
}

fn dimless_swimmer(d: &Dimless) -> Result<Swimmer, String> {
    let p = Params::slender(d.alpha, 1.0, d.eta, d.h)
        .map_err(|e| format!("invalid parameters: {e}"))?;
    Swimmer::new(p, d.model).map_err(|e| format!("invalid parameters: {e}"))
}

/// Why a command stopped.
enum Failure {
    /// An error for the user (exit code 1).
    Error(String),
    /// Standard output was closed by the reader (`| head`): stop quietly (exit code 0).
    ClosedPipe,
}

impl From<String> for Failure {
    fn from(e: String) -> Self {
        Failure::Error(e)
    }
}

/// Write `text` to standard output: a closed pipe ends the command quietly,
/// any other failure (a full disk, `> /dev/full`) is an I/O error.
fn emit(text: &str) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(Failure::ClosedPipe),
        Err(e) => Err(Failure::Error(format!("I/O error writing to standard output: {e}"))),
    }
}

/// Write `text` to `path` ("-": standard output).
fn write_out(path: &std::path::Path, text: &str) -> Result<(), Failure> {
    if path.as_os_str() == "-" {
        emit(text)
    } else {
        std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
        Ok(())
    }
}

fn notes(notes: &[String]) {
    for n in notes {
        eprintln!("note: {n}");
    }
}

/// The CSV of a summary, refused when there is no continued branch to write.
fn summary_csv(s: &report::Summary) -> Result<String, String> {
    if s.diagram.is_none() && s.conic.is_none() {
        return Err(format!(
            "no continued branch to write as CSV ({})",
            s.notes.first().map_or("the continuation found none", String::as_str)
        ));
    }
    Ok(report::csv::summary_csv(s))
}

fn paper(out: PathBuf, samples: u32) -> Result<(), Failure> {
    let res = Resolution { samples: samples as usize, ..Resolution::default() };
    let mut text = Vec::new();
    report::paper::run(&out, &res, &mut text, &mut |m| eprintln!("{m}")).map_err(|e| e.to_string())?;
    emit(&String::from_utf8_lossy(&text))
}

/// A failed analysis, with the dimensionless parameters it failed at.
fn analysis_failed(sw: &Swimmer, e: impl std::fmt::Display) -> String {
    let p = sw.params();
    let short = report::paper::short;
    format!("at alpha = {}, eta = {}, h = {}: {e}", short(p.alpha), short(p.eta), short(p.h))
}

fn summary(dimless: Dimless, json: bool) -> Result<(), Failure> {
    let sw = dimless_swimmer(&dimless)?;
    let s = report::summarize(&sw, &resolution(&dimless.search)).map_err(|e| analysis_failed(&sw, e))?;
    notes(&s.notes);
    if json {
        emit(&format!("{}\n", report::json::summary_json(&s)))
    } else {
        emit(&report::paper::summary_text(&s))
    }
}

fn physical(phys: Physical, search: Search, json: bool, csv: Option<PathBuf>) -> Result<(), Failure> {
    let pp = phys.params();
    let s = report::summarize_physical(&pp, phys.model, &resolution(&search)).map_err(|e| match report::summary::physical_swimmer(&pp, phys.model) {
        Ok((sw, _)) => analysis_failed(&sw, e),
        Err(_) => e.to_string(),
    })?;
    notes(&s.summary.notes);
    if let Some(path) = csv {
        write_out(&path, &summary_csv(&s.summary)?)?;
    }
    if json {
        emit(&format!("{}\n", report::json::physical_json(&s)))
    } else {
        emit(&report::paper::physical_text(&s))
    }
}

fn branch(dimless: Dimless, csv: PathBuf) -> Result<(), Failure> {
    let sw = dimless_swimmer(&dimless)?;
    let s = report::summarize(&sw, &resolution(&dimless.search)).map_err(|e| analysis_failed(&sw, e))?;
    notes(&s.notes);
    write_out(&csv, &summary_csv(&s)?)
}

fn simulate(f_hz: f64, phys: Physical, window: Window, json: bool) -> Result<(), Failure> {
    let pp = phys.params();
    let rs = nanoswim::simulate::RunSettings { window_time: window.window, max_time: window.max_time, mean_tol: window.mean_tol, ..Default::default() };
    let r = nanoswim::simulate::simulate(&pp, f_hz, phys.model, &rs)
        .map_err(|e| e.to_string())?;
    if json {
        emit(&format!("{}\n", report::json::simulation_json(&r)))
    } else {
        emit(&report::paper::simulation_text(&r))
    }
}

fn sweep(f_min: f64, f_max: f64, n: u32, tol_hz: f64, phys: Physical, csv: Option<PathBuf>) -> Result<(), Failure> {
    if f_max <= f_min {
        return Err(format!(
            "--f-max ({}) must exceed --f-min ({})",
            report::paper::short(f_max),
            report::paper::short(f_min)
        )
        .into());
    }
    let pp = phys.params();
    let freqs = nanoswim::simulate::linear_frequencies(f_min, f_max, n as usize).map_err(|e| e.to_string())?;
    // progress about every 5 %, at least every 100 frequencies (sweeps with n >= 40)
    let every = (freqs.len() / 20).clamp(1, 100);
    let progress = |done: usize, total: usize| {
        if done == 0 {
            eprintln!(
                "[sweep] simulating {total} frequencies in {} .. {} Hz ...",
                report::paper::short(f_min),
                report::paper::short(f_max)
            );
        } else if total >= 40 && (done % every == 0 || done == total) {
            eprintln!("[sweep] {done}/{total} frequencies done");
        }
    };
    let sw = nanoswim::simulate::sweep_with_progress(
        &pp,
        phys.model,
        &freqs,
        &nanoswim::simulate::RunSettings::default(),
        tol_hz,
        &progress,
    )
    .map_err(|e| e.to_string())?;
    emit(&report::paper::sweep_text(&sw))?;
    if let Some(path) = csv {
        write_out(&path, &report::csv::sweep_csv(&sw))?;
    }
    Ok(())
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Curve(a) => run_curve(a),
        Command::Map(a) => run_map(a),
        Command::Orbit { at, json } => orbit(at, json),
        Command::Orbits { at, from, to, max_steps, csv } => orbits(at, from, to, max_steps, csv),
        Command::Paper { out, samples } => paper(out, samples),
        Command::Summary { dimless, json } => summary(dimless, json),
        Command::Physical { phys, search, json, csv } => physical(phys, search, json, csv),
        Command::Simulate { f_hz, phys, window, json } => simulate(f_hz, phys, window, json),
        Command::Sweep { f_min, f_max, n, tol_hz, phys, csv } => sweep(f_min, f_max, n, tol_hz, phys, csv),
        Command::Branch { dimless, csv } => branch(dimless, csv),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    ExitCode::from(2)
                } else {
                    ExitCode::SUCCESS
                };
            }
            // one line: clap's message and tips up to its usage section, joined
            let msg = e.to_string();
            let line: Vec<&str> = msg
                .lines()
                .map(str::trim)
                .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .filter(|l| !l.is_empty())
                .collect();
            let line = if line.is_empty() {
                "error: bad arguments".to_string()
            } else {
                line.join(" ")
            };
            eprintln!("{line} (see nanoswim --help)");
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) | Err(Failure::ClosedPipe) => ExitCode::SUCCESS,
        Err(Failure::Error(e)) => {
            eprintln!("error: {}", e.lines().next().unwrap_or("failed"));
            ExitCode::from(1)
        }
    }
}
