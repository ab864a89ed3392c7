//! Robustness: every public constructor and entry point of the model,
//! closed-form and simulation layers, fed normal values, edge values and
//! garbage from a seeded generator, returns a typed error or an `Ok` without
//! NaN, never panics; plus the specific reproducers of bad library input.

use crate::common;
use common::Rng;
use nanoswim::analysis::{bifurcation_diagram, start_from_guess, AnalysisError, DiagramSettings};
use nanoswim::branches::{self, RootTolerance, TumblingState};
use nanoswim::model::physical::Magnetism;
use nanoswim::model::{ModelError, ModelVariant, Params, PhysicalParams, Swimmer};
use nanoswim::nalgebra::{Matrix3, Vector3};
use nanoswim::simulate::{self, Frame, IntegratorSettings, RunSettings, State};

/// Edge and garbage values mixed into every draw.
const EDGES: [f64; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::MIN_POSITIVE,
    5e-324,
    1e-308,
    1e308,
    -1e308,
    f64::MAX,
    f64::MIN,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e-14,
    1e14,
];

/// A value: one draw in three from the edges, else uniform in `[lo, hi]`
/// or log-uniform over `10^-20 .. 10^20` with a random sign.
fn draw(r: &mut Rng, lo: f64, hi: f64) -> f64 {
    match r.next_u64() % 6 {
        0 | 1 => EDGES[(r.next_u64() % EDGES.len() as u64) as usize],
        2 => {
            let v = 10f64.powf(r.uniform(-20.0, 20.0));
            if r.next_u64() % 2 == 0 { v } else { -v }
        }
        _ => r.uniform(lo, hi),
    }
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn rotation(r: &mut Rng) -> Matrix3<f64> {
    nanoswim::model::chart::euler_zxz(r.uniform(-3.0, 3.0), r.uniform(0.0, 3.1), r.uniform(-3.0, 3.0))
}

/// A matrix that is a rotation, a non-rotation (2 I, 0, a reflection) or garbage.
fn orientation(r: &mut Rng) -> Matrix3<f64> {
    match r.next_u64() % 5 {
        0 => Matrix3::identity() * 2.0,
        1 => Matrix3::zeros(),
        2 => Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)),
        3 => Matrix3::from_fn(|_, _| draw(r, -1.0, 1.0)),
        _ => rotation(r),
    }
}

fn assert_params_ok(p: &Params) {
    let d = &p.drag;
    assert!(
        finite(&[p.alpha, p.omega, p.eta, p.h, d.head.c_t, d.head.c_n, d.head.d_t, d.head.d_n, d.tail.c_t, d.tail.c_n, d.tail.d_t, d.tail.d_n]),
        "NaN in Ok: {p:?}"
    );
}

fn assert_branch_point_ok(p: &branches::BranchPoint) {
    assert!(
        finite(&[p.omega, p.delta, p.theta, p.psi, p.beta, p.vz, p.pitch, p.gamma1, p.gamma2]) && finite(p.qa.as_slice()),
        "NaN in Ok: {p:?}"
    );
}

/// Model layer: parameter constructors, physical conversion, body rates.
#[test]
fn model_entry_points_never_panic_nor_return_nan() {
    let mut r = Rng::new(0x5eed_0001);
    for _ in 0..3000 {
        let (alpha, omega, eta, h) = (draw(&mut r, 0.0, 5.0), draw(&mut r, 0.0, 20.0), draw(&mut r, 0.1, 5.0), draw(&mut r, -2.0, 2.0));
        if let Ok(p) = Params::slender(alpha, omega, eta, h) {
            assert_params_ok(&p);
            let variant = if r.next_u64() % 2 == 0 { ModelVariant::FirstPrinciples } else { ModelVariant::PaperPrinted };
            let sw = Swimmer::new(p, variant).expect("valid params give a swimmer");
            let q = orientation(&mut r);
            let delta = draw(&mut r, -3.0, 3.0);
            if let Ok(b) = sw.body_rates(&q, delta) {
                assert!(finite(b.w_rel.as_slice()) && finite(b.v_body.as_slice()) && b.delta_dot.is_finite(), "NaN in Ok at {p:?}, {q}, {delta}");
                // only rotations are accepted
                assert!((q.transpose() * q - Matrix3::identity()).norm() < 1e-6 && q.determinant() > 0.0, "{q}");
            }
        }
        if let Ok(p) = Params::paper_simplified(alpha, omega) {
            assert_params_ok(&p);
        }
        let nominal = PhysicalParams::paper_nominal();
        let pp = PhysicalParams {
            k: if r.next_u64() % 2 == 0 { nominal.k } else { draw(&mut r, 0.0, 1e-16) },
            b: if r.next_u64() % 2 == 0 { nominal.b } else { draw(&mut r, 1e-3, 0.1) },
            magnetism: match r.next_u64() % 3 {
                0 => nominal.magnetism,
                1 => Magnetism::Magnetization(draw(&mut r, 1e3, 1e5)),
                _ => Magnetism::Moment(draw(&mut r, 1e-16, 1e-14)),
            },
            l1: if r.next_u64() % 2 == 0 { nominal.l1 } else { draw(&mut r, 1e-6, 1e-5) },
            l2: if r.next_u64() % 2 == 0 { nominal.l2 } else { draw(&mut r, 1e-6, 1e-5) },
            radius1: if r.next_u64() % 2 == 0 { nominal.radius1 } else { draw(&mut r, 1e-8, 1e-6) },
            radius2: if r.next_u64() % 2 == 0 { nominal.radius2 } else { draw(&mut r, 1e-8, 1e-6) },
            mu: if r.next_u64() % 2 == 0 { nominal.mu } else { draw(&mut r, 1e-3, 1.0) },
            h: if r.next_u64() % 2 == 0 { 0.0 } else { draw(&mut r, -2.0, 2.0) },
        };
        let f = draw(&mut r, 0.1, 50.0);
        if let Ok(u) = pp.units() {
            assert!(u.t_m.is_normal() && u.t_m > 0.0 && u.l1.is_finite(), "{pp:?}: {u:?}");
        }
        if let Ok(p) = pp.to_params(f) {
            assert_params_ok(&p);
            assert!(p.alpha >= 0.0 && (pp.k == 0.0 || p.alpha.is_normal()), "alpha underflowed: {pp:?}");
            assert!(f == 0.0 || p.omega.is_normal(), "omega underflowed: {pp:?}, f = {f}");
        }
    }
}

/// Closed forms: tumbling and helical roots, sampled branches, root finder.
#[test]
fn closed_forms_never_panic_nor_return_nan() {
    let mut r = Rng::new(0x5eed_0002);
    for i in 0..300 {
        let Ok(p) = Params::slender(draw(&mut r, 0.05, 3.0), 1.0, draw(&mut r, 0.2, 3.0), if i % 3 == 0 { draw(&mut r, -1.0, 1.0) } else { 0.0 }) else {
            continue;
        };
        let sw = Swimmer::first_principles(p).unwrap();
        let w = draw(&mut r, 0.01, 10.0);
        if let Ok(d) = branches::tumbling_delta(&sw, w) {
            assert!(d.is_finite(), "{p:?} {w}");
        }
        if let Ok(list) = branches::helical_at(&sw, w) {
            list.iter().for_each(|(_, pt)| assert_branch_point_ok(pt));
        }
        let range = (draw(&mut r, 0.01, 1.0), draw(&mut r, 1.0, 5.0));
        let n = [0, 1, 2, 7, usize::MAX, 1 << 40][(r.next_u64() % 6) as usize];
        if let Ok(b) = branches::tumbling_branch(&sw, TumblingState::A, range, n) {
            assert!(n <= branches::MAX_GRID);
            b.points.iter().for_each(assert_branch_point_ok);
        }
        if let Ok(bs) = branches::helical_branches(&sw, range, n.min(8)) {
            bs.iter().flat_map(|b| b.points.iter()).for_each(assert_branch_point_ok);
        }
        let (a, b) = (draw(&mut r, -1.0, 0.0), draw(&mut r, 0.0, 1.0));
        if let Ok(roots) = branches::find_roots_in(|x| x * x - 0.25, a, b, n.min(1000), RootTolerance::default()) {
            for x in roots {
                assert!((x.abs() - 0.5).abs() < 1e-9, "root {x} of x^2 - 1/4 on [{a}, {b}]");
            }
        }
    }
}

/// Simulation: integrator, settings, frequency grids and short runs.
#[test]
fn simulation_entry_points_never_panic_nor_return_nan() {
    let mut r = Rng::new(0x5eed_0003);
    let sw = Swimmer::first_principles(Params::paper_simplified(0.5, 1.0).unwrap()).unwrap();
    for _ in 0..200 {
        let settings = IntegratorSettings {
            rtol: if r.next_u64() % 2 == 0 { 1e-8 } else { draw(&mut r, 1e-12, 1e-4) },
            atol: if r.next_u64() % 2 == 0 { 1e-10 } else { draw(&mut r, 1e-14, 1e-4) },
            h_max: if r.next_u64() % 2 == 0 { None } else { Some(draw(&mut r, 1e-3, 1.0)) },
            ..Default::default()
        };
        let start = State {
            t: if r.next_u64() % 2 == 0 { 0.0 } else { draw(&mut r, -5.0, 5.0) },
            position: Vector3::zeros(),
            orientation: orientation(&mut r),
            delta: draw(&mut r, -3.0, 3.0),
        };
        // spans: short, or garbage that is refused (a long span is bounded only by max_steps)
        let span = match r.next_u64() % 4 {
            0 => [f64::NAN, f64::INFINITY, -1.0, 0.0, 1e308, 1e12][(r.next_u64() % 6) as usize],
            _ => r.uniform(0.0, 3.0),
        };
        let t_end = start.t + span;
        let dt = match r.next_u64() % 4 {
            0 => [f64::NAN, 0.0, -1.0, 1e-12, 5e-324][(r.next_u64() % 5) as usize],
            _ => r.uniform(0.01, 1.0),
        };
        let frame = if r.next_u64() % 2 == 0 { Frame::Rotating } else { Frame::Lab };
        if let Ok(tr) = simulate::integrate(&sw, frame, &start, t_end, dt, &settings) {
            for s in &tr.samples {
                assert!(s.t.is_finite() && s.delta.is_finite() && finite(s.position.as_slice()) && finite(s.orientation.as_slice()), "NaN in Ok");
            }
        }
        let n = [0, 1, 2, 5, usize::MAX, 1 << 40][(r.next_u64() % 6) as usize];
        if let Ok(f) = simulate::linear_frequencies(draw(&mut r, 0.1, 5.0), draw(&mut r, 5.0, 50.0), n) {
            assert!(f.len() == n && finite(&f));
        }
        let rs = RunSettings {
            transient: draw(&mut r, 0.0, 200.0),
            window_periods: [0, 1, 20, usize::MAX][(r.next_u64() % 4) as usize],
            window_time: draw(&mut r, 1.0, 50.0),
            samples_per_period: [0, 3, 32, 100_000_000][(r.next_u64() % 4) as usize],
            max_time: draw(&mut r, 100.0, 5000.0),
            decay_ratio: draw(&mut r, 0.0, 1.0),
            ..Default::default()
        };
        let _ = rs.validate();
    }
    // short runs of the whole pipeline at garbage frequencies and axial fields:
    // refused up front or finished, never a NaN
    let pp = PhysicalParams::paper_nominal();
    for f in [f64::NAN, -3.0, 0.0, 1e-308, 1e-6, 1e4, 1e308, 3.0] {
        for h in [0.0, 1e308, f64::NAN] {
            let p = PhysicalParams { h, ..pp };
            if let Ok(rep) = simulate::simulate(&p, f, ModelVariant::FirstPrinciples, &RunSettings::default()) {
                assert!(finite(&[rep.vz_um_s, rep.slip_hz, rep.delta, rep.theta]), "f = {f}, h = {h}: {rep:?}");
            }
        }
    }
}

/// `body_rates` and `start_from_guess` refuse what is not a rotation.
#[test]
fn non_rotations_are_refused() {
    let sw = Swimmer::first_principles(Params::paper_simplified(0.5, 1.0).unwrap()).unwrap();
    let cs = DiagramSettings::default().continuation;
    for q in [Matrix3::identity() * 2.0, Matrix3::zeros(), Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0))] {
        assert!(matches!(sw.body_rates(&q, 0.5), Err(ModelError::NotARotation { .. })), "{q}");
        let e = start_from_guess(&sw, &q, 0.5, 1.0, &cs).unwrap_err();
        assert!(matches!(e, AnalysisError::Model(ModelError::NotARotation { .. })), "{e:?}");
    }
    // a rotation goes through
    assert!(sw.body_rates(&Matrix3::identity(), 0.5).is_ok());
}

/// Overflowing rates and underflowing scales are errors, not inf/NaN or zero in an `Ok`.
#[test]
fn extreme_magnitudes_are_refused() {
    let q = nanoswim::model::chart::euler_zxz(0.1, 1.0, 0.2);
    // huge but representable rates are fine; overflow is an error
    let mut refused = 0;
    for (alpha, omega, h) in [(1e308, 1.0, 0.0), (0.5, 1e308, 0.0), (0.5, 1.0, 1e308), (f64::MAX, f64::MAX, f64::MAX)] {
        let sw = Swimmer::first_principles(Params::slender(alpha, omega, 1.0, h).unwrap()).unwrap();
        match sw.body_rates(&q, 0.5) {
            Ok(b) => assert!(finite(b.w_rel.as_slice()) && finite(b.v_body.as_slice()) && b.delta_dot.is_finite(), "{alpha} {omega} {h}: {b:?}"),
            Err(ModelError::OutOfRange { .. }) => refused += 1,
            Err(e) => panic!("{alpha} {omega} {h}: {e:?}"),
        }
    }
    assert!(refused >= 1);
    let nominal = PhysicalParams::paper_nominal();
    for p in [
        PhysicalParams { magnetism: Magnetism::Magnetization(1e308), ..nominal },
        PhysicalParams { l1: 1e308, ..nominal },
        PhysicalParams { radius1: 1e-308, radius2: 1e-308, ..nominal },
    ] {
        let e = p.to_params(5.0).unwrap_err();
        assert!(matches!(e, ModelError::OutOfRange { .. }), "{p:?}: {e:?}");
    }
    let e = nominal.to_params(1e-308).unwrap_err();
    assert!(matches!(e, ModelError::OutOfRange { .. }), "{e:?}");
}

/// `bifurcation_diagram` reads omega_0 and the step-out from stability and
/// the Hopf test: switching either off is refused.
#[test]
fn diagram_needs_stability_and_hopf() {
    let sw = Swimmer::first_principles(Params::paper_simplified(0.5, 1.0).unwrap()).unwrap();
    for (stability, hopf) in [(false, true), (true, false), (false, false)] {
        let mut s = DiagramSettings::default();
        s.continuation.detect.stability = stability;
        s.continuation.detect.hopf = hopf;
        let e = bifurcation_diagram(&sw, &s).unwrap_err();
        assert!(matches!(e, AnalysisError::InvalidSettings { .. }), "{e:?}");
    }
}

/// The re-exports are the crate's own versions: vectors built with
/// `nanoswim::nalgebra` feed a `Problem` (written against the crate's nalgebra)
/// through the prelude, whose names leave a user's `Result<T, E>` alone.
#[test]
fn prelude_and_reexports() {
    use nanoswim::nalgebra::{Const, OVector};
    use nanoswim::prelude::*;
    fn residual_at<P: Problem<N = Const<1>>>(p: &P, x: f64, par: f64) -> f64 {
        p.residual::<f64>(&OVector::<f64, Const<1>>::new(x), par)[0]
    }
    fn user(x: f64) -> Result<f64, String> {
        if x > 0.0 { Ok(x) } else { Err("negative".into()) }
    }
    // cusp p + x - x^3: zero at (x, p) = (1, 0), p + 1 - 1 = 0.5 at (1, 0.5)
    assert_eq!(residual_at(&common::problems::Cusp, 1.0, 0.0), 0.0);
    assert_eq!(residual_at(&common::problems::Cusp, 1.0, 0.5), 0.5);
    assert_eq!(user(1.0), Ok(1.0));
    let d = nanoswim::num_dual::Dual64::from_re(1.0);
    assert_eq!(d.re, 1.0);
}
