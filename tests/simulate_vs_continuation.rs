//! Time integration (`nanoswim::simulate`) against the continuation
//! (`nanoswim::analysis::bifurcation_diagram`): convergence to every stable
//! equilibrium family, growth/decay rates versus the continuation's
//! eigenvalues on both sides of every stability change, mean `V_z` versus the
//! branch value, and the nominal step-out frequency versus time integration.
//!
//! Run with `--nocapture` to see the numbers quoted in `docs/simulation.md`.

use nalgebra::{Complex, Matrix4, Vector3, Vector4};
use nanoswim::analysis::{bifurcation_diagram, Diagram, DiagramSettings, StepOut, SwimmerBranch, SwimmerPoint};
use nanoswim::model::{ExpChart, ModelVariant, Params, PhysicalParams, Swimmer};
use nanoswim::simulate::*;
use rayon::prelude::*;

// ---------------------------------------------------------------- set-up

/// The parameter sets of issue 5: simplified model at alpha = 0.4 and 1 and
/// the nominal (spheroid-drag) swimmer, each in both model variants.
fn cases() -> Vec<(String, Swimmer, f64)> {
    let mut out = Vec::new();
    for variant in ModelVariant::ALL {
        for alpha in [0.4, 1.0] {
            let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), variant).unwrap();
            out.push((format!("simplified alpha={alpha} {}", variant.name()), sw, 100.0));
        }
        let sw = Swimmer::new(PhysicalParams::paper_nominal().to_params(1.0).unwrap(), variant).unwrap();
        out.push((format!("nominal {}", variant.name()), sw, 30.0));
    }
    out
}

fn diagram(sw: &Swimmer, omega_max: f64) -> Diagram {
    bifurcation_diagram(sw, &DiagramSettings { omega_max, ..DiagramSettings::default() }).unwrap()
}

fn diagrams() -> Vec<(String, Swimmer, Diagram)> {
    cases().into_par_iter().map(|(n, sw, w)| { let d = diagram(&sw, w); (n, sw, d) }).collect()
}

/// An equilibrium of the continuation, in the chart centred at it.
struct Eq<'a> {
    p: &'a SwimmerPoint,
    sw: Swimmer,
    chart: ExpChart,
    jac: Matrix4<f64>,
}

impl<'a> Eq<'a> {
    fn new(sw: &Swimmer, p: &'a SwimmerPoint) -> Self {
        let sw = sw.with_omega(p.omega).unwrap();
        let chart = ExpChart::new(p.rotation);
        let x0 = Vector4::new(0.0, 0.0, 0.0, p.delta);
        let (f, jac): (Vector4<f64>, Matrix4<f64>) = num_dual::jacobian(|x| sw.regular_field(&chart, &x).unwrap(), &x0);
        assert!(f.norm() < 1e-9, "continuation point at omega {} is not an equilibrium: |f| = {:.2e}", p.omega, f.norm());
        Eq { p, sw, chart, jac }
    }

    /// Start state `Q = Q_e exp([du]), delta_e + dd`.
    fn start(&self, dx: &Vector4<f64>) -> State {
        let q = self.chart.rotation(&Vector3::new(dx[0], dx[1], dx[2]));
        State::from_relative(0.0, self.p.omega, Vector3::zeros(), q, self.p.delta + dx[3])
    }

    /// Chart coordinates of a sample minus those of the equilibrium.
    fn offset(&self, s: &Sample) -> Vector4<f64> {
        let u = self.chart.coordinates(&s.relative);
        Vector4::new(u[0], u[1], u[2], s.delta - self.p.delta)
    }

    /// `|Q - Q_e|_F + |delta - delta_e|`.
    fn state_error(&self, s: &Sample) -> f64 {
        (s.relative - self.p.rotation).norm() + (s.delta - self.p.delta).abs()
    }

    /// Eigenvector of the Jacobian for the eigenvalue nearest `lambda` (inverse iteration).
    fn eigenvector(&self, lambda: Complex<f64>) -> Vector4<Complex<f64>> {
        let j = self.jac.map(|a| Complex::new(a, 0.0));
        let shift = lambda + Complex::new(1e-9, 1e-9) * lambda.norm().max(1.0);
        let lu = (j - Matrix4::identity() * shift).lu();
        let mut v = Vector4::repeat(Complex::new(1.0, 0.3));
        for _ in 0..4 {
            v = lu.solve(&v).unwrap();
            v /= Complex::new(v.norm(), 0.0);
        }
        v
    }
}

fn lead(p: &SwimmerPoint) -> Complex<f64> {
    *p.eigenvalues.iter().max_by(|a, b| a.re.total_cmp(&b.re)).unwrap()
}

fn tight() -> IntegratorSettings {
    IntegratorSettings::default().with_tolerances(1e-13, 1e-16)
}

// ------------------------------------------------------------ rate fit

/// Growth rate of a perturbation of size `eps` along the eigenvector of
/// `lambda` (its real part for a complex pair), from a least-squares fit of
/// `log |x(t) - x_e|` over a window; samples at multiples of `pi / Im lambda`
/// for a complex pair (where the linear solution is exactly `+-e^{a t} x_0`).
fn measured_rate(eq: &Eq, lambda: Complex<f64>, eps: f64) -> (f64, f64) {
    let v = eq.eigenvector(lambda);
    let re = v.map(|c| c.re);
    let dx = re / re.norm() * eps;
    let a = lambda.re.abs().max(1e-4);
    let (dt, n) = if lambda.im.abs() > 1e-9 {
        let half = std::f64::consts::PI / lambda.im.abs();
        let total = (2.0 / a).clamp(2.0, 40.0).max(4.0 * half);
        let k = (total / half / 8.0).ceil().max(1.0);
        (k * half, ((total / (k * half)).ceil() as usize).max(4))
    } else {
        let total = (2.0 / a).clamp(1.0, 40.0);
        (total / 8.0, 8)
    };
    let t_end = dt * n as f64;
    let traj = integrate(&eq.sw, Frame::Rotating, &eq.start(&dx), t_end, dt, &tight()).unwrap();
    let pts: Vec<(f64, f64)> = traj.samples.iter().map(|s| (s.t, eq.offset(s).norm().ln())).collect();
    let m = pts.len() as f64;
    let (st, sy) = pts.iter().fold((0.0, 0.0), |(a, b), (t, y)| (a + t, b + y));
    let (tm, ym) = (st / m, sy / m);
    let (num, den) = pts.iter().fold((0.0, 0.0), |(a, b), (t, y)| (a + (t - tm) * (y - ym), b + (t - tm) * (t - tm)));
    (num / den, t_end)
}

// ------------------------------------------------------------ 1. convergence

/// Stable segments (maximal runs of consecutive stable points) of a branch.
fn stable_segments(b: &SwimmerBranch) -> Vec<&[SwimmerPoint]> {
    b.points.split(|p| !p.stable()).filter(|s| !s.is_empty()).collect()
}

#[test]
fn converges_to_every_stable_equilibrium() {
    let ds = diagrams();
    // up to 3 points per stable segment, away from the bifurcations
    // (|Re lambda_1| >= LAMBDA_MIN, else convergence to 1e-6 takes too long)
    const LAMBDA_MIN: f64 = 0.02;
    let mut jobs = Vec::new();
    for (name, sw, d) in &ds {
        let branches = std::iter::once(("tumbling".to_string(), &d.tumbling))
            .chain(d.helical.iter().map(|h| (format!("helical{:+}", h.twin), &h.branch)));
        // the nominal helical branch is a closed loop through both twins that
        // the continuation runs around several times: keep the first stable
        // segment of each sense of swimming per branch
        for (bname, b) in branches {
            let mut senses = Vec::new();
            for seg in stable_segments(b) {
                let sense = seg.iter().map(|p| p.vz).sum::<f64>() > 0.0;
                if senses.contains(&sense) {
                    continue;
                }
                senses.push(sense);
                let ok: Vec<&SwimmerPoint> = seg.iter().filter(|p| lead(p).re < -LAMBDA_MIN && p.omega > 0.0).collect();
                if ok.is_empty() {
                    continue;
                }
                let mut seen: Vec<usize> = (0..3).map(|i| i * (ok.len() - 1) / 2).collect();
                seen.dedup();
                for i in seen {
                    jobs.push((name.clone(), bname.clone(), *sw, ok[i].clone()));
                }
            }
        }
    }
    let results: Vec<(String, f64, f64, f64, f64)> = jobs
        .par_iter()
        .map(|(name, bname, sw, p)| {
            let eq = Eq::new(sw, p);
            let dx = Vector4::new(1e-3, -2e-3, 1.5e-3, 1e-3);
            let t = 14.0 / -lead(p).re;
            let s = IntegratorSettings::default().with_tolerances(1e-9, 1e-12);
            let traj = integrate(&eq.sw, Frame::Rotating, &eq.start(&dx), t, t, &s).unwrap();
            let err0 = eq.state_error(&traj.samples[0]);
            let err = eq.state_error(traj.last().unwrap());
            (format!("{name} {bname}"), p.omega, t, err0, err)
        })
        .collect();
    let mut worst: f64 = 0.0;
    for (n, w, t, e0, e) in &results {
        println!("converge {n:<44} omega {w:8.4}  t {t:7.1}  error {e0:.2e} -> {e:.2e}");
        worst = worst.max(*e);
        assert!(*e < 1e-6, "{n} at omega {w}: state error {e:.3e} after t = {t}");
    }
    println!("{} stable equilibria, worst final state error {worst:.2e}", results.len());
    // every diagram contributed stable tumbling and stable helical points
    for (name, _, _) in &ds {
        assert!(results.iter().any(|r| r.0.starts_with(&format!("{name} tumbling"))), "{name}: no tumbling point");
        assert!(results.iter().any(|r| r.0.starts_with(&format!("{name} helical"))), "{name}: no helical point");
    }
}
