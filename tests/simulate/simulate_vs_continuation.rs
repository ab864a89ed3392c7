//! Time integration (`nanoswim::simulate`) against the continuation
//! (`nanoswim::analysis::bifurcation_diagram`): convergence to every stable
//! equilibrium family, growth/decay rates versus the continuation's
//! eigenvalues on both sides of every stability change, mean `V_z` versus the
//! branch value, and the nominal step-out frequency versus time integration.
//!
//! Run with `--nocapture` to see the numbers quoted in `docs/simulation.md`.

use nalgebra::{Complex, Matrix4, Vector3, Vector4};
use nanoswim::analysis::{bifurcation_diagram, Diagram, DiagramSettings, StepOut, SwimmerBranch, SwimmerPoint};
use nanoswim::continuation::BifurcationKind;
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

/// The six diagrams, computed once for all tests of this file.
fn diagrams() -> &'static [(String, Swimmer, Diagram)] {
    static D: std::sync::OnceLock<Vec<(String, Swimmer, Diagram)>> = std::sync::OnceLock::new();
    D.get_or_init(|| cases().into_par_iter().map(|(n, sw, w)| { let d = diagram(&sw, w); (n, sw, d) }).collect())
}

/// An equilibrium of the continuation, refined by Newton (num-dual Jacobian)
/// in the chart centred at it: the continuation's points satisfy `|f| <=
/// residual_tol`, which near a bifurcation displaces them along the slow mode
/// by `|f| / |lambda|`, more than the perturbations used for the rates.
struct Eq<'a> {
    p: &'a SwimmerPoint,
    sw: Swimmer,
    chart: ExpChart,
    /// The refined equilibrium in `chart` (`|u| ~ 1e-15`).
    xe: Vector4<f64>,
    jac: Matrix4<f64>,
}

impl<'a> Eq<'a> {
    fn new(sw: &Swimmer, p: &'a SwimmerPoint) -> Self {
        let sw = sw.with_omega(p.omega).unwrap();
        let fj = |chart: &ExpChart, x: &Vector4<f64>| -> (Vector4<f64>, Matrix4<f64>) { num_dual::jacobian(|y| sw.regular_field(chart, &y).unwrap(), x) };
        let chart0 = ExpChart::new(p.rotation);
        let mut x = Vector4::new(0.0, 0.0, 0.0, p.delta);
        let (f0, _) = fj(&chart0, &x);
        assert!(f0.norm() < 1e-8, "continuation point at omega {} is not an equilibrium: |f| = {:.2e}", p.omega, f0.norm());
        for _ in 0..6 {
            let (f, j) = fj(&chart0, &x);
            x -= j.lu().solve(&f).unwrap();
        }
        // re-centre (ExpChart::new re-orthonormalises) and polish there
        let chart = ExpChart::new(chart0.rotation(&Vector3::new(x[0], x[1], x[2])));
        let mut xe = Vector4::new(0.0, 0.0, 0.0, x[3]);
        for _ in 0..3 {
            let (f, j) = fj(&chart, &xe);
            xe -= j.lu().solve(&f).unwrap();
        }
        let (f, jac) = fj(&chart, &xe);
        assert!(f.norm() < 1e-13 * (1.0 + p.omega) * 20.0, "refined residual {:.2e} at omega {}", f.norm(), p.omega);
        Eq { p, sw, chart, xe, jac }
    }

    /// Start state `Q = Q_e exp([du]), delta_e + dd`.
    fn start(&self, dx: &Vector4<f64>) -> State {
        let x = self.xe + dx;
        let q = self.chart.rotation(&Vector3::new(x[0], x[1], x[2]));
        State::from_relative(0.0, self.p.omega, Vector3::zeros(), q, x[3])
    }

    /// Chart coordinates of a sample minus those of the equilibrium.
    fn offset(&self, s: &Sample) -> Vector4<f64> {
        let u = self.chart.coordinates(&s.relative);
        Vector4::new(u[0], u[1], u[2], s.delta) - self.xe
    }

    /// `|Q - Q_e|_F + |delta - delta_e|` against the continuation's point.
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
        // fix the arbitrary complex phase (a real eigenvector comes out real)
        let k = (0..4).max_by(|&a, &b| v[a].norm().total_cmp(&v[b].norm())).unwrap();
        let ph = v[k] / Complex::new(v[k].norm(), 0.0);
        v.map(|c| c / ph)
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
    // a faster-growing mode, seeded at round-off level, must stay negligible:
    // window <= 8 / (Re lambda_max - Re lambda)
    let gap = eq.jac.complex_eigenvalues().iter().map(|e| e.re - lambda.re).fold(0.0, f64::max);
    let a = lambda.re.abs().max(1e-4).max(gap / 4.0);
    let (dt, n) = if lambda.im.abs() > 1e-9 {
        let half = std::f64::consts::PI / lambda.im.abs();
        let total = (2.0 / a).clamp(2.0, 60.0).max(4.0 * half);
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
    for (name, sw, d) in ds {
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
    for (name, _, _) in ds {
        assert!(results.iter().any(|r| r.0.starts_with(&format!("{name} tumbling"))), "{name}: no tumbling point");
        assert!(results.iter().any(|r| r.0.starts_with(&format!("{name} helical"))), "{name}: no helical point");
    }
}

// ------------------------------------------------- 2. rates at stability changes

/// The continuation points on either side of the stability change at
/// `b_omega` along `branch`: the last point before / first after where
/// `n_unstable` changes between `before` and `after`, moved outward while the
/// crossing eigenvalue is below `4e-4` (complex) or `2e-3` (real) in real part (up to 30 points).
fn sides(branch: &SwimmerBranch, before: usize, after: usize, b_omega: f64, hopf: bool) -> Option<(&SwimmerPoint, &SwimmerPoint)> {
    let pts = &branch.points;
    let i = (1..pts.len())
        .filter(|&i| pts[i - 1].n_unstable == before && pts[i].n_unstable == after)
        .min_by(|&a, &b| (pts[a].omega - b_omega).abs().total_cmp(&(pts[b].omega - b_omega).abs()))?;
    let small = |p: &SwimmerPoint| crossing(p, hopf).re.abs() < if hopf { 4e-4 } else { 2e-3 };
    let (mut lo, mut hi) = (i - 1, i);
    while small(&pts[lo]) && lo > 0 && pts[lo - 1].n_unstable == before && i - lo < 30 {
        lo -= 1;
    }
    while small(&pts[hi]) && hi + 1 < pts.len() && pts[hi + 1].n_unstable == after && hi - i < 30 {
        hi += 1;
    }
    Some((&pts[lo], &pts[hi]))
}

/// The eigenvalue that crosses: the real one (fold, branch point) or the
/// complex one (Hopf) nearest the imaginary axis.
fn crossing(p: &SwimmerPoint, hopf: bool) -> Complex<f64> {
    *p.eigenvalues
        .iter()
        .filter(|e| (e.im.abs() > 1e-9) == hopf)
        .min_by(|a, b| a.re.abs().total_cmp(&b.re.abs()))
        .unwrap()
}

struct RateCheck {
    label: String,
    omega: f64,
    which: &'static str,
    lambda: Complex<f64>,
    measured: f64,
    window: f64,
}

fn rate_checks(label: &str, sw: &Swimmer, p: &SwimmerPoint, hopf: bool) -> Vec<RateCheck> {
    let eq = Eq::new(sw, p);
    let mut ls = vec![("leading", lead(p))];
    let c = crossing(p, hopf);
    if (c - lead(p)).norm() > 1e-9 && (c.conj() - lead(p)).norm() > 1e-9 {
        ls.push(("crossing", c));
    }
    ls.into_iter()
        .map(|(which, lambda)| {
            // the continuation's eigenvalue must be one of the direct Jacobian's
            let direct = eq.jac.complex_eigenvalues();
            let d = direct.iter().map(|e| (e - lambda).norm()).fold(f64::INFINITY, f64::min);
            assert!(d < 1e-7 * lambda.norm().max(1.0), "{label}: eigenvalue {lambda} not in the Jacobian's {direct:?}");
            // small enough that the quadratic terms (a fold's) do not bend the
            // rate, large enough above round-off for the slow Hopf pairs
            let eps = if lambda.im.abs() > 1e-9 { 1e-5 } else { (1e-3 * lambda.re.abs()).clamp(1e-8, 1e-6) };
            let (measured, window) = measured_rate(&eq, lambda, eps);
            RateCheck { label: label.to_string(), omega: p.omega, which, lambda, measured, window }
        })
        .collect()
}

#[test]
fn rates_equal_eigenvalues_at_every_stability_change() {
    let ds = diagrams();
    let mut jobs: Vec<(String, Swimmer, &SwimmerPoint, bool)> = Vec::new();
    for (name, sw, d) in ds {
        for b in d.tumbling.bifurcations.iter().filter(|b| b.unstable_before != b.unstable_after) {
            let (nb, na) = (b.unstable_before.unwrap(), b.unstable_after.unwrap());
            let hopf = b.kind == BifurcationKind::Hopf;
            let (lo, hi) = sides(&d.tumbling, nb, na, b.point.omega, hopf).expect("points on both sides");
            let l = format!("{name} tumbling {:?} {nb}->{na} at {:.5}", b.kind, b.point.omega);
            jobs.push((format!("{l} below"), *sw, lo, hopf));
            jobs.push((format!("{l} above"), *sw, hi, hopf));
        }
        if let Some(w) = d.step_out.omega() {
            let h = d.stable_helical().unwrap();
            let hopf = matches!(d.step_out, StepOut::Hopf { .. });
            // the step-out is located on the closed form: the engine's record is the nearest one
            // (none when the step-out lies past the continued branch)
            let near = h.branch.bifurcations.iter().min_by(|a, b| (a.point.omega - w).abs().total_cmp(&(b.point.omega - w).abs()));
            let Some(after) = near.filter(|b| (b.point.omega - w).abs() < 1e-3 * w).and_then(|b| b.unstable_after) else { continue };
            let (lo, hi) = sides(&h.branch, 0, after, w, hopf).unwrap();
            let l = format!("{name} step-out {} at {w:.5}", d.step_out.kind());
            jobs.push((format!("{l} below"), *sw, lo, hopf));
            jobs.push((format!("{l} above"), *sw, hi, hopf));
        }
    }
    let checks: Vec<RateCheck> = jobs.par_iter().flat_map(|(l, sw, p, hopf)| rate_checks(l, sw, p, *hopf)).collect();
    let mut worst: f64 = 0.0;
    for c in &checks {
        let rel = (c.measured - c.lambda.re).abs() / c.lambda.re.abs();
        worst = worst.max(rel);
        println!(
            "rate {:<66} omega {:9.5} {:<8} lambda {:+.6}{:+.4}i measured {:+.6} (window {:5.1}) rel {rel:.1e}",
            c.label, c.omega, c.which, c.lambda.re, c.lambda.im, c.measured, c.window
        );
    }
    for c in &checks {
        let rel = (c.measured - c.lambda.re).abs() / c.lambda.re.abs();
        assert!(rel < 0.01, "{} ({}): measured {} vs Re lambda {}", c.label, c.which, c.measured, c.lambda.re);
        assert_eq!(c.measured > 0.0, c.lambda.re > 0.0);
    }
    // every diagram has omega_0 and the tumbling fold; the printed-coupling
    // simplified model and the nominal swimmer also step out
    for (name, _, d) in ds {
        assert!(d.omega_0.is_some(), "{name}: no omega_0");
        assert!(checks.iter().filter(|c| c.label.starts_with(&format!("{name} tumbling"))).count() >= 4);
    }
    println!("{} rate checks, worst relative difference {worst:.2e}", checks.len());
}

// ------------------------------------------------------------ 3. mean V_z

#[test]
fn mean_vz_of_synchronous_runs_equals_the_branch_value() {
    let nominal = Swimmer::new(PhysicalParams::paper_nominal().to_params(1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let simplified = Swimmer::new(Params::paper_simplified(1.0, 1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let ds = [("nominal", nominal, diagram(&nominal, 30.0)), ("simplified alpha=1", simplified, diagram(&simplified, 30.0))];
    let mut jobs = Vec::new();
    for (name, sw, d) in &ds {
        let h = d.stable_helical().unwrap();
        let seg = stable_segments(&h.branch)[0];
        for target in [2.0, 5.0, 8.0] {
            let p = seg.iter().min_by(|a, b| (a.omega - target).abs().total_cmp(&(b.omega - target).abs())).unwrap();
            jobs.push((*name, *sw, p));
        }
        let t = d.tumbling.points.iter().find(|p| p.stable() && p.omega > 0.3).unwrap();
        jobs.push((*name, *sw, t));
    }
    let res: Vec<(String, f64, f64, f64, Regime)> = jobs
        .par_iter()
        .map(|(name, sw, p)| {
            let eq = Eq::new(sw, p);
            let settings = RunSettings { start: eq.start(&Vector4::new(1e-4, -1e-4, 1e-4, 1e-4)), ..RunSettings::default() };
            let run = run_swimmer(&eq.sw, &settings).unwrap();
            (name.to_string(), p.omega, run.evidence.mean_velocity[2], p.vz, run.regime)
        })
        .collect();
    for (n, w, vz, branch, regime) in &res {
        println!("vz {n:<20} omega {w:8.4} {regime:<9} run {vz:+.12} branch {branch:+.12} diff {:.1e}", (vz - branch).abs());
    }
    for (n, w, vz, branch, regime) in &res {
        assert!(regime.is_synchronous(), "{n} at {w}: {regime}");
        assert!((vz - branch).abs() < 1e-6, "{n} at {w}: run {vz} vs branch {branch}");
    }
    assert!(res.iter().filter(|r| r.4 == Regime::Helical && r.3.abs() > 1e-3).count() >= 6);
}

// ------------------------------------------- 4. nominal step-out vs simulation

/// The continuation's step-out of the nominal swimmer against time
/// integration: the sweep from the paper's start (`docs/simulation.md`) put
/// the helical -> asynchronous change at 14.31-14.50 Hz; the continuation's
/// fold is above that bracket. Between the two, the stable helical state
/// coexists with the asynchronous motion the paper's start falls into; a
/// bisection started from the helical state itself brackets the fold; above
/// the fold the swimmer jumps to asynchronous motion (no nearby stable state).
#[test]
fn nominal_step_out_agrees_with_simulation() {
    let phys = PhysicalParams::paper_nominal();
    let units = phys.units().unwrap();
    let (_, _, d) = diagrams().iter().find(|c| c.0 == "nominal first-principles").unwrap();
    let StepOut::Fold { omega: w_s, .. } = d.step_out else { panic!("nominal step-out is {:?}", d.step_out) };
    let f_s = units.hz(w_s);
    let w0 = d.omega_0.as_ref().unwrap().point.omega;
    println!("nominal first-principles: omega_0 = {w0:.6} ({:.4} Hz), step-out fold at omega = {w_s:.6} ({f_s:.4} Hz)", units.hz(w0));
    assert!(f_s > 14.5 && f_s < 15.0);
    // the helical state at the fold, as start for all runs below
    let h = d.stable_helical().unwrap();
    let seg = stable_segments(&h.branch)[0];
    let near = |w: f64| seg.iter().min_by(|a, b| (a.omega - w).abs().total_cmp(&(b.omega - w).abs())).unwrap();
    let fold_pt = near(w_s);
    let settings = |q: nalgebra::Matrix3<f64>, delta: f64| RunSettings {
        start: State::from_relative(0.0, 1.0, Vector3::zeros(), q, delta),
        integrator: IntegratorSettings::default().with_tolerances(1e-9, 1e-12),
        ..RunSettings::default()
    };
    let from_fold = settings(fold_pt.rotation, fold_pt.delta);
    // State::from_relative at t = 0 does not depend on omega: R_1 = Q.
    let f_mid = 14.6;
    let p_mid = near(units.omega(f_mid));
    let jobs: Vec<(&str, f64, RunSettings)> = vec![
        ("paper start", f_mid, RunSettings { integrator: from_fold.integrator, ..RunSettings::default() }),
        ("helical branch state", f_mid, settings(p_mid.rotation, p_mid.delta)),
        ("helical state at the fold", f_s + 0.05, from_fold),
    ];
    let reports: Vec<SimulationReport> =
        jobs.par_iter().map(|(_, f, s)| simulate(&phys, *f, ModelVariant::FirstPrinciples, s).unwrap()).collect();
    for ((what, f, _), r) in jobs.iter().zip(&reports) {
        println!("  {f:.4} Hz from {what:<26}: {} (settled {}), V_z {:+.6} um/s, slip {:+.4} Hz", r.regime, r.settled, r.vz_um_s, r.slip_hz);
    }
    assert_eq!(reports[0].regime, Regime::Asynchronous, "paper start at {f_mid} Hz");
    assert_eq!(reports[1].regime, Regime::Helical, "helical start at {f_mid} Hz");
    // V_z of the branch at f_mid (linear interpolation between the two
    // branch points around it): the simulation's to a few percent
    let w_mid = units.omega(f_mid);
    let pair = seg.windows(2).find(|w| (w[0].omega - w_mid) * (w[1].omega - w_mid) <= 0.0).expect("f_mid inside the stable segment");
    let lam = (w_mid - pair[0].omega) / (pair[1].omega - pair[0].omega);
    let vz_mid = pair[0].vz + lam * (pair[1].vz - pair[0].vz);
    assert!((reports[1].vz - vz_mid).abs() < 0.05 * vz_mid.abs(), "{} vs {vz_mid}", reports[1].vz);
    assert_eq!(reports[2].regime, Regime::Asynchronous, "just above the fold");
    assert!(reports[2].slip_hz.abs() > 0.1);
    // bisection from the fold state brackets the continuation's fold
    let t = bisect(&phys, ModelVariant::FirstPrinciples, (f_mid, Regime::Helical), (f_s + 0.05, Regime::Asynchronous), &from_fold, 0.04).unwrap();
    println!("  bisection from the fold state: {:.4}-{:.4} Hz; continuation fold {f_s:.4} Hz", t.bracket.0, t.bracket.1);
    assert!(t.bracket.0 <= f_s && f_s <= t.bracket.1 + 1e-9, "bracket {:?} vs fold {f_s}", t.bracket);
}

/// Issue 5's open question: how much of the difference from the paper comes
/// from the spheroid drag? omega_0 and the step-out in Hz (nominal t_m) for
/// the nominal spheroid coefficients and for the simplified model at the
/// nominal alpha, both variants. (Numbers only; quoted in docs/simulation.md.)
#[test]
fn drag_model_versus_simplified_at_nominal_alpha() {
    let phys = PhysicalParams::paper_nominal();
    let units = phys.units().unwrap();
    let alpha = phys.alpha();
    let simplified: Vec<(String, Swimmer, Diagram)> = ModelVariant::ALL
        .par_iter()
        .map(|v| {
            let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), *v).unwrap();
            (format!("simplified alpha={alpha:.5} {}", v.name()), sw, diagram(&sw, 400.0))
        })
        .collect();
    let nominal = diagrams().iter().filter(|c| c.0.starts_with("nominal"));
    let nominal_cases = nominal.clone();
    let mut rows = Vec::new();
    for (name, _, d) in nominal_cases.chain(simplified.iter()) {
        let w0 = d.omega_0.as_ref().expect("omega_0").point.omega;
        let so = match &d.step_out {
            StepOut::Hopf { omega, l1, imag, .. } => format!("Hopf omega {omega:.4} = {:.2} Hz (|Im| {imag:.3}, l1 {l1:?})", units.hz(*omega)),
            StepOut::Fold { omega, .. } => format!("fold omega {omega:.4} = {:.2} Hz", units.hz(*omega)),
            StepOut::NotFound { search_limit } => format!("none up to omega {search_limit:.1} = {:.0} Hz", units.hz(*search_limit)),
        };
        println!("{name:<44} omega_0 {w0:.5} = {:.4} Hz; step-out {so}", units.hz(w0));
        rows.push((name.clone(), units.hz(w0), d.step_out.clone()));
    }
    // omega_0 of every diagram is the closed-form junction, in Hz through t_m:
    // f_0 = omega_0 / (2 pi t_m)
    let t_m = units.t_m;
    for ((name, sw, _), r) in nominal.clone().chain(simplified.iter()).zip(&rows) {
        let w0 = nanoswim::branches::omega_0(sw).unwrap().omega;
        let f0 = w0 / (2.0 * std::f64::consts::PI * t_m);
        assert!((r.1 - f0).abs() <= 1e-9 * f0, "{name}: omega_0 {} Hz vs closed form {f0} Hz", r.1);
    }
}
