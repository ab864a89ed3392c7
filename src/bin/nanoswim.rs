//! `nanoswim`: the command-line front door of the crate (see `nanoswim --help`).
//!
//! Commands: `paper`, `summary`, `physical`, `branch` (continuation and
//! closed forms) and `simulate`, `sweep` (time integration). Every number
//! comes from the library (`nanoswim::analysis`, `nanoswim::branches`,
//! `nanoswim::simulate`), every table, record and picture from
//! `nanoswim::report`. Bad arguments give a one-line error and exit code 2;
//! a failed computation exits with code 1.

use clap::{Args, Parser, Subcommand};
use nanoswim::model::physical::Magnetism;
use nanoswim::model::{ModelVariant, Params, PhysicalParams, Swimmer};
use nanoswim::report::{self, Resolution};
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
    /// The paper's numbers beside the paper's claims, and its figures (SVG + PNG) in DIR.
    Paper {
        /// Output directory for the pictures.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Samples per closed-form curve in the figures (fewer: faster).
        #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(10..=5000))]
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
        /// Also write every continued point as CSV (same columns as `branch`).
        #[arg(long)]
        csv: Option<PathBuf>,
    },
    /// Every continued point of the bifurcation diagram as CSV (h = 0).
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
        #[arg(long, value_parser = positive, allow_negative_numbers = true)]
        f_hz: f64,
        #[command(flatten)]
        phys: Physical,
        /// Print one JSON object (keys regime, vz_um_s, slip_hz, delta, theta, beta).
        #[arg(long)]
        json: bool,
    },
    /// A curve of bifurcations in two parameters: omega_0 or the step-out against a model parameter.
    Curve(CurveArgs),
    /// Time integration over a range of frequencies (in parallel), regime transitions by bisection.
    Sweep {
        /// Lowest frequency (Hz, > 0).
        #[arg(long, value_parser = positive, allow_negative_numbers = true)]
        f_min: f64,
        /// Highest frequency (Hz, > f-min).
        #[arg(long, value_parser = positive, allow_negative_numbers = true)]
        f_max: f64,
        /// Number of frequencies (>= 2).
        #[arg(long, value_parser = clap::value_parser!(u32).range(2..=10000))]
        n: u32,
        /// Bisection tolerance of the transitions (Hz).
        #[arg(long, default_value_t = 0.1, value_parser = positive, allow_negative_numbers = true)]
        tol_hz: f64,
        #[command(flatten)]
        phys: Physical,
        /// Write one row per frequency as CSV ("-": standard output).
        #[arg(long)]
        csv: Option<PathBuf>,
    },
}

/// Which curve `nanoswim curve` continues.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum CurveWhat {
    /// The tumbling-to-helical pitchfork omega_0.
    Omega0,
    /// The step-out (Hopf or fold) of the stable helical branch.
    StepOut,
}

/// Arguments of `nanoswim curve`.
#[derive(Args, Debug)]
struct CurveArgs {
    /// omega0 or step-out.
    #[arg(value_enum)]
    what: CurveWhat,
    /// The parameter along the curve (alpha: joint stiffness over magnetic torque).
    #[arg(long, default_value = "alpha")]
    param: String,
    /// Lower end of the parameter range (> 0).
    #[arg(long, allow_negative_numbers = true)]
    from: f64,
    /// Upper end of the parameter range (> from).
    #[arg(long, allow_negative_numbers = true)]
    to: f64,
    /// Values at which a point is placed exactly (comma-separated, within [from, to]).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    at: Vec<f64>,
    /// Model variant.
    #[arg(long, default_value = "first-principles", value_parser = parse_model)]
    model: ModelVariant,
    /// Value of alpha where the step-out curve is started (default: the first --at value, else the geometric mean of the range).
    #[arg(long, allow_negative_numbers = true)]
    alpha: Option<f64>,
    /// Tail-to-head length ratio (> 0).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    eta: f64,
    /// Axial field component (0: planar field).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    h: f64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Write the points as CSV ("-": standard output).
    #[arg(long)]
    csv: Option<PathBuf>,
}

fn curve_point_json(p: &nanoswim::analysis::SwimmerCurvePoint) -> serde_json::Value {
    let mut o = serde_json::json!({ "value": p.value, "omega": p.omega, "delta": p.delta, "type": p.kind });
    if let Some(l1) = p.l1 {
        o["l1"] = serde_json::json!(l1);
    }
    if let Some(im) = p.imag {
        o["imag"] = serde_json::json!(im);
    }
    o
}

fn run_curve(a: CurveArgs) -> Result<(), String> {
    use nanoswim::analysis::{omega0_curve, step_out_curve, SwimmerCurveSettings};
    if a.param != "alpha" {
        return Err(format!("--param {}: only alpha is continued so far", a.param));
    }
    if !(a.from.is_finite() && a.to.is_finite() && a.from > 0.0) {
        return Err(format!("--from {} --to {}: alpha must be finite and > 0", a.from, a.to));
    }
    if a.from >= a.to {
        return Err(format!("--from {} must be < --to {}", a.from, a.to));
    }
    if let Some(v) = a.at.iter().find(|v| !(**v >= a.from && **v <= a.to)) {
        return Err(format!("--at {v} lies outside [{}, {}]", a.from, a.to));
    }
    if !(a.json || a.csv.is_some()) {
        return Err("give --json or --csv FILE".into());
    }
    let p = Params::slender(a.from, 1.0, a.eta, a.h).map_err(|e| format!("invalid parameters: {e}"))?;
    let sw = Swimmer::new(p, a.model).map_err(|e| format!("invalid parameters: {e}"))?;
    let mut s = SwimmerCurveSettings::new(a.from, a.to);
    s.at = a.at.clone();
    let curve = match a.what {
        CurveWhat::Omega0 => omega0_curve(&sw, &s),
        CurveWhat::StepOut => {
            let start = a.alpha.or_else(|| a.at.first().copied()).unwrap_or((a.from * a.to).sqrt());
            step_out_curve(&sw, start, &s)
        }
    }
    .map_err(|e| e.to_string())?;
    if let Some(path) = &a.csv {
        let mut t = String::from("value,omega,delta,type,l1\n");
        for p in &curve.points {
            t.push_str(&format!("{},{},{},{},{}\n", p.value, p.omega, p.delta, p.kind, p.l1.map(|v| v.to_string()).unwrap_or_default()));
        }
        write_out(path, &t)?;
    }
    if a.json {
        let mut o = serde_json::json!({
            "kind": curve.kind,
            "param": a.param,
            "model": a.model.name(),
            "eta": a.eta,
            "h": a.h,
            "points": curve.points.iter().map(curve_point_json).collect::<Vec<_>>(),
            "at": curve.at.iter().map(curve_point_json).collect::<Vec<_>>(),
            "special": curve.special.iter().map(|c| serde_json::json!({ "type": c.kind, "value": c.value, "omega": c.omega, "delta": c.delta })).collect::<Vec<_>>(),
        });
        if let Some((v, r)) = &curve.search_limit {
            o["search_limit"] = serde_json::json!(v);
            o["reason"] = serde_json::json!(r);
        }
        println!("{o}");
    }
    Ok(())
}

fn parse_model(s: &str) -> Result<ModelVariant, String> {
    ModelVariant::from_name(s)
        .ok_or_else(|| format!("unknown model `{s}` (expected first-principles or paper-printed)"))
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
    /// Step-out search limit in omega = Omega t_m (default: the library's).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    omega_max: Option<f64>,
}

#[derive(Args, Debug, Clone)]
struct Dimless {
    /// Stiffness alpha = k/(b m) (> 0).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    alpha: f64,
    /// Tail-to-head length ratio eta = l2/l1 (slender links).
    #[arg(long, default_value_t = 1.0, value_parser = positive, allow_negative_numbers = true)]
    eta: f64,
    /// Axial field component h (field b (cos, sin, h)).
    #[arg(long, default_value_t = 0.0, value_parser = finite, allow_negative_numbers = true)]
    h: f64,
    /// Model variant.
    #[arg(long, default_value = "first-principles", value_parser = parse_model)]
    model: ModelVariant,
    #[command(flatten)]
    search: Search,
}

#[derive(Args, Debug, Clone)]
struct Physical {
    /// Joint stiffness k (N m / rad).
    #[arg(long, value_parser = non_negative, allow_negative_numbers = true)]
    k: Option<f64>,
    /// Field amplitude b (T).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    b: Option<f64>,
    /// Head magnetisation M (A/m).
    #[arg(long, value_parser = positive, conflicts_with = "moment", allow_negative_numbers = true)]
    magnetization: Option<f64>,
    /// Head magnetic moment m (A m^2), instead of --magnetization.
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    moment: Option<f64>,
    /// Head length l1 (m).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    l1: Option<f64>,
    /// Tail length l2 (m).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    l2: Option<f64>,
    /// Minor radius of both links (m).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    radius: Option<f64>,
    /// Viscosity mu (Pa s).
    #[arg(long, value_parser = positive, allow_negative_numbers = true)]
    mu: Option<f64>,
    /// Axial field component h.
    #[arg(long, value_parser = finite, allow_negative_numbers = true)]
    h: Option<f64>,
    /// Model variant.
    #[arg(long, default_value = "first-principles", value_parser = parse_model)]
    model: ModelVariant,
}

impl Physical {
    fn params(&self) -> PhysicalParams {
        let mut p = PhysicalParams::paper_nominal();
        if let Some(v) = self.k {
            p.k = v;
        }
        if let Some(v) = self.b {
            p.b = v;
        }
        if let Some(v) = self.magnetization {
            p.magnetism = Magnetism::Magnetization(v);
        }
        if let Some(v) = self.moment {
            p.magnetism = Magnetism::Moment(v);
        }
        if let Some(v) = self.l1 {
            p.l1 = v;
        }
        if let Some(v) = self.l2 {
            p.l2 = v;
        }
        if let Some(v) = self.radius {
            p.radius1 = v;
            p.radius2 = v;
        }
        if let Some(v) = self.mu {
            p.mu = v;
        }
        if let Some(v) = self.h {
            p.h = v;
        }
        p
    }
}

fn resolution(search: &Search) -> Resolution {
    let r = Resolution::default();
    match search.omega_max {
        Some(w) => r.with_omega_max(w),
        None => r,
    }
}

fn dimless_swimmer(d: &Dimless) -> Result<Swimmer, String> {
    let p = Params::slender(d.alpha, 1.0, d.eta, d.h)
        .map_err(|e| format!("invalid parameters: {e}"))?;
    Swimmer::new(p, d.model).map_err(|e| format!("invalid parameters: {e}"))
}

/// Write `text` to `path` ("-": standard output).
fn write_out(path: &std::path::Path, text: &str) -> Result<(), String> {
    if path.as_os_str() == "-" {
        print!("{text}");
    } else {
        std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Curve(a) => run_curve(a),
        Command::Paper { out, samples } => {
            let res = Resolution {
                samples: samples as usize,
                ..Resolution::default()
            };
            report::paper::run(&out, &res, &mut std::io::stdout(), &mut |m| {
                eprintln!("{m}")
            })
            .map(|_| ())
            .map_err(|e| e.to_string())
        }
        Command::Summary { dimless, json } => {
            let sw = dimless_swimmer(&dimless)?;
            let s =
                report::summarize(&sw, &resolution(&dimless.search)).map_err(|e| e.to_string())?;
            if json {
                println!("{}", report::json::summary_json(&s));
            } else {
                print!("{}", report::paper::summary_text(&s));
            }
            for n in &s.notes {
                eprintln!("note: {n}");
            }
            Ok(())
        }
        Command::Physical {
            phys,
            search,
            json,
            csv,
        } => {
            let pp = phys.params();
            let s = report::summarize_physical(&pp, phys.model, &resolution(&search))
                .map_err(|e| e.to_string())?;
            if let Some(path) = csv {
                write_out(&path, &report::csv::summary_csv(&s.summary))?;
            }
            if json {
                println!("{}", report::json::physical_json(&s));
            } else {
                print!("{}", report::paper::physical_text(&s));
            }
            for n in &s.summary.notes {
                eprintln!("note: {n}");
            }
            Ok(())
        }
        Command::Simulate { f_hz, phys, json } => {
            let pp = phys.params();
            let r = nanoswim::simulate::simulate(
                &pp,
                f_hz,
                phys.model,
                &nanoswim::simulate::RunSettings::default(),
            )
            .map_err(|e| e.to_string())?;
            if json {
                println!("{}", report::json::simulation_json(&r));
            } else {
                print!("{}", report::paper::simulation_text(&r));
            }
            Ok(())
        }
        Command::Sweep {
            f_min,
            f_max,
            n,
            tol_hz,
            phys,
            csv,
        } => {
            if f_max <= f_min {
                return Err(format!("--f-max ({f_max}) must exceed --f-min ({f_min})"));
            }
            let pp = phys.params();
            let freqs = nanoswim::simulate::linear_frequencies(f_min, f_max, n as usize)
                .map_err(|e| e.to_string())?;
            eprintln!(
                "[sweep] simulating {} frequencies in {f_min} .. {f_max} Hz ...",
                freqs.len()
            );
            let sw = nanoswim::simulate::sweep(
                &pp,
                phys.model,
                &freqs,
                &nanoswim::simulate::RunSettings::default(),
                tol_hz,
            )
            .map_err(|e| e.to_string())?;
            print!("{}", report::paper::sweep_text(&sw));
            if let Some(path) = csv {
                write_out(&path, &report::csv::sweep_csv(&sw))?;
            }
            Ok(())
        }
        Command::Branch { dimless, csv } => {
            let sw = dimless_swimmer(&dimless)?;
            if sw.params().h != 0.0 {
                return Err("branch: continued branches need h = 0 (no planar tumbling to start from otherwise)".into());
            }
            let s =
                report::summarize(&sw, &resolution(&dimless.search)).map_err(|e| e.to_string())?;
            for n in &s.notes {
                eprintln!("note: {n}");
            }
            write_out(&csv, &report::csv::summary_csv(&s))
        }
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
            // one line: clap's message up to its usage/tip section, joined
            let msg = e.to_string();
            let line: Vec<&str> = msg
                .lines()
                .map(str::trim)
                .take_while(|l| {
                    !l.starts_with("Usage:")
                        && !l.starts_with("tip:")
                        && !l.starts_with("For more information")
                })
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
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.lines().next().unwrap_or("failed"));
            ExitCode::from(1)
        }
    }
}
