//! `analysis::conic_diagram`: the helical families for any `h`, `eta`, drag,
//! started from the conic closed form, continued with the engine.
//!
//! What is asserted is what was measured (see `docs/branches.md`, section
//! "Conic and eta continuation"); the paper's claims are quoted in the tests
//! where they differ.

use nalgebra::Vector4;
use nanoswim::analysis::{bifurcation_diagram, conic_closed_form_at, conic_diagram, ConicDiagram, ConicFamily, ConicSettings, DiagramSettings};
use nanoswim::branches::omega_0;
use nanoswim::model::{ExpChart, ModelVariant, Params, PhysicalParams, Swimmer};

fn settings(omega_start: f64, omega_min: f64, omega_max: f64) -> ConicSettings {
    ConicSettings { omega_start, omega_min, omega_max, continuation: small_steps() }
}

/// Steps of at most 0.05 in arclength: the families' ranges are compared
/// with `omega_0` to within one step.
fn small_steps() -> nanoswim::continuation::ContinuationSettings {
    nanoswim::continuation::ContinuationSettings { ds: 0.01, ds_max: 0.05, max_steps: 8000, newton_tol: 1e-9, newton_max_iter: 20, ..Default::default() }
}

fn print(name: &str, d: &ConicDiagram) {
    println!("== {name}: {} roots at omega = {}, {} families", d.roots.len(), d.omega_start, d.families.len());
    for r in &d.roots {
        println!("  root {} delta = {:.6} family {:?} err {:?}", r.kind.name(), r.point.delta, r.family, r.error);
    }
    for (i, f) in d.families.iter().enumerate() {
        let (lo, hi) = f.omega_range();
        let stable_range = f.branch.points.iter().filter(|p| p.stable()).map(|p| p.omega).fold((f64::INFINITY, f64::NEG_INFINITY), |a, w| (a.0.min(w), a.1.max(w)));
        println!(
            "  family {i} [{}] omega {lo:.4}..{hi:.4}, {} pts, stable omega {:.4}..{:.4}, stops {:?}, junction {:?}, step-out {:?}",
            f.label,
            f.branch.points.len(),
            stable_range.0,
            stable_range.1,
            f.stops,
            f.junction,
            f.step_out
        );
        for c in &f.changes {
            println!("    {:?} omega {:.6} delta {:.6} unstable {:?} -> {:?} hopf {:?}", c.kind, c.omega, c.delta, c.unstable_before, c.unstable_after, c.hopf.map(|h| (h.omega, h.l1)));
        }
    }
}

/// Every point is an equilibrium of the model and the conic closed form at its delta.
fn check_points(sw: &Swimmer, f: &ConicFamily) -> (usize, f64, f64) {
    let mut worst_cf = (0.0f64, 0.0f64);
    for p in &f.branch.points {
        let s = sw.with_omega(p.omega).unwrap();
        let g = s.regular_field(&ExpChart::new(p.rotation), &Vector4::new(0.0, 0.0, 0.0, p.delta)).unwrap();
        assert!(g.norm() < 1e-9, "|g| = {} at omega {}", g.norm(), p.omega);
        let (w, r) = conic_closed_form_at(sw, p.delta, p.omega, f.twin).unwrap();
        worst_cf.0 = worst_cf.0.max((w - p.omega).abs() / p.omega.max(1.0));
        worst_cf.1 = worst_cf.1.max((r - p.rotation).norm());
    }
    (f.branch.points.len(), worst_cf.0, worst_cf.1)
}


fn conic_case(h: f64) -> (Swimmer, ConicDiagram) {
    let sw = Swimmer::first_principles(Params::slender(1.0, 1.0, 1.0, h).unwrap()).unwrap();
    let d = conic_diagram(&sw, &settings(2.0, 0.05, 10.0)).unwrap();
    print(&format!("h = {h}"), &d);
    (sw, d)
}

#[test]
fn conic_h02_and_h1_equilibria_and_closed_form() {
    for h in [0.2, 1.0] {
        let (sw, d) = conic_case(h);
        assert!(!d.families.is_empty());
        for f in &d.families {
            let (n, ew, er) = check_points(&sw, f);
            println!("  {}: {n} points, closed form: max rel omega err {ew:.2e}, max rotation err {er:.2e}", f.label);
            assert!(ew < 1e-8 && er < 1e-8, "closed form mismatch: omega {ew:e}, rotation {er:e}");
            // the user-visible label's sign is the swimming direction (median V_z of the
            // continued points), never the internal s_psi
            let mut vz: Vec<f64> = f.branch.points.iter().map(|p| p.vz).collect();
            vz.sort_by(f64::total_cmp);
            let median = vz[vz.len() / 2];
            let sign = if median > 0.0 { '+' } else { '-' };
            assert!(f.label.starts_with(sign) && !f.label.contains("s="), "h {h}: label `{}` vs median V_z {median}", f.label);
        }
        assert!(d.families.iter().any(|f| f.label.starts_with('+')) && d.families.iter().any(|f| f.label.starts_with('-')), "h {h}: families of both directions");
        // symmetry lost: the + and - families swim at different |V_z| (measured at omega = 1, 3)
        let plus = d.families.iter().find(|f| f.twin == nanoswim::branches::Twin::Plus).unwrap();
        let minus = d.families.iter().find(|f| f.twin == nanoswim::branches::Twin::Minus).unwrap();
        for w in [1.0, 3.0] {
            let (a, b) = (nearest(&plus.branch.points, w).vz, nearest(&minus.branch.points, w).vz);
            println!("  h {h}: |V_z| near omega {w}: + {:.5}, - {:.5}", a.abs(), b.abs());
            assert!((a.abs() - b.abs()).abs() > 1e-3);
        }
    }
}

/// Newton at `omega` from `guess` (a point of another run): the common state.
fn state_at(sw: &Swimmer, guess: &nanoswim::analysis::SwimmerPoint, omega: f64) -> (f64, nalgebra::Matrix3<f64>) {
    let cs = ConicSettings::default().continuation;
    let (chart, start) = nanoswim::analysis::start_from_guess(sw, &guess.rotation, guess.delta, omega, &cs).unwrap();
    (start.x[3], chart.rotation(&nalgebra::Vector3::new(start.x[0], start.x[1], start.x[2])))
}

fn nearest<'a>(pts: &'a [nanoswim::analysis::SwimmerPoint], omega: f64) -> &'a nanoswim::analysis::SwimmerPoint {
    pts.iter().min_by(|a, b| (a.omega - omega).abs().total_cmp(&(b.omega - omega).abs())).unwrap()
}

#[test]
fn eta_not_one_matches_the_pitchfork_diagram() {
    for eta in [0.5, 2.0] {
        let sw = Swimmer::first_principles(Params::slender(1.0, 1.0, eta, 0.0).unwrap()).unwrap();
        let w0 = omega_0(&sw).unwrap().omega;
        let d = bifurcation_diagram(&sw, &DiagramSettings { omega_max: 10.0, ..DiagramSettings::default() }).unwrap();
        let c = conic_diagram(&sw, &settings(2.0 * w0, 0.05, 10.0)).unwrap();
        print(&format!("eta = {eta}, h = 0 (closed-form omega_0 = {w0:.8})"), &c);
        // the conic families reach tumbling at the closed-form omega_0: each
        // family's junction with tumbling is located there, and its range starts there
        for f in &c.families {
            let j = f.junction.unwrap_or_else(|| panic!("eta {eta}: family {:+} has no junction, range {:?}", f.sense, f.omega_range()));
            println!("junction {j} vs omega_0 {w0}: {:e}", (j - w0) / w0);
            assert!((j - w0).abs() < 1e-8 * w0, "junction {j} vs omega_0 {w0}");
            // the family's last computed point lies within one step (ds_max) of the junction
            let lo = f.omega_range().0;
            assert!(lo >= w0 * (1.0 - 1e-12) && lo - w0 <= small_steps().ds_max, "eta {eta}: range {:?} vs omega_0 {w0}", f.omega_range());
        }
        let bpt = d.omega_0.as_ref().unwrap_or_else(|| panic!("eta {eta}: no omega_0 (tumbling stop {:?})", d.tumbling.stop));
        let bp = bpt.point.omega;
        assert!((bp - w0).abs() < 1e-8 * w0);
        let born: Vec<_> = d.helical.iter().filter(|h| (h.from_omega - bp).abs() < 1e-12).collect();
        assert_eq!(born.len(), 2);
        for h in born {
            // the conic family with the same sense of swimming
            let f = c.families.iter().find(|f| f.sense == h.twin).expect("family with the same sense");
            for wc in [1.3 * w0, 3.0 * w0] {
                let q = nearest(&h.branch.points, wc);
                let p = nearest(&f.branch.points, q.omega);
                let (dd, r) = state_at(&sw, p, q.omega);
                println!("  eta {eta} sense {:+}: omega {:.6} delta diagram {:.12} conic {:.12}", f.sense, q.omega, q.delta, dd);
                assert!((dd - q.delta).abs() < 1e-8 && (r - q.rotation).norm() < 1e-8);
            }
            // same stability along both
            assert_eq!(f.step_out.as_ref().map(|s| s.kind()), Some(nanoswim::analysis::first_loss_of_stability(&h.branch).kind()));
        }
    }
}

#[test]
fn physical_spheroids_with_axial_drag() {
    let pp = PhysicalParams::paper_nominal();
    let units = pp.units().unwrap();
    let params = pp.to_params(1.0).unwrap();
    assert!(params.drag.head.d_t > 0.0 && params.drag.tail.d_t > 0.0);
    let sw = Swimmer::new(params, ModelVariant::FirstPrinciples).unwrap();
    let j = omega_0(&sw).unwrap();
    let d = bifurcation_diagram(&sw, &DiagramSettings { omega_max: 20.0 * j.omega, continuation: small_steps(), ..DiagramSettings::default() }).unwrap();
    println!("tumbling: {} pts, omega {:?}..{:?}, stop {:?}, bifs {:?}", d.tumbling.points.len(), d.tumbling.points.first().map(|p| p.omega), d.tumbling.points.last().map(|p| p.omega), d.tumbling.stop, d.tumbling.bifurcations.iter().map(|b| (b.kind, b.point.omega, b.unstable_before, b.unstable_after)).collect::<Vec<_>>());
    let bp = d.omega_0.as_ref().expect("pitchfork").point.omega;
    println!("spheroids: alpha = {:.6}, t_m = {:.4e} s, omega_0 engine {bp:.10} closed form {:.10} ({:.4} Hz)", params.alpha, units.t_m, j.omega, units.hz(j.omega));
    assert!((bp - j.omega).abs() < 1e-8 * j.omega);
    println!("  h = 0 step-out: {:?} -> {:?} Hz", d.step_out, d.step_out.omega().map(|w| units.hz(w)));
    for h in [0.0, 0.2] {
        let swh = Swimmer::new(Params { h, ..params }, ModelVariant::FirstPrinciples).unwrap();
        let c = conic_diagram(&swh, &settings(2.0 * j.omega, 0.05 * j.omega, 20.0 * j.omega)).unwrap();
        print(&format!("spheroids h = {h}"), &c);
        assert!(!c.families.is_empty());
        for f in c.stable_families() {
            let so = f.step_out.as_ref().unwrap();
            let vmax = f.branch.points.iter().filter(|p| p.stable()).map(|p| p.vz.abs()).fold(0.0, f64::max);
            println!("  {} step-out {} at {:?} Hz, V_max(stable) {:.3} um/s", f.label, so.kind(), so.omega().map(|w| units.hz(w)), units.um_per_s(vmax));
        }
    }
}
