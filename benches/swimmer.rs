//! The engine on the swimmer (`SwimmerProblem`, alpha = 1, simplified
//! parameters, first-principles variant): one continuation step with
//! stability, one stability evaluation, the pieces of a step, and a whole
//! helical branch from omega_0 to omega = 100 continued in omega and, continued
//! in ln omega (`ParameterMap::Log`), to 100, 1000 and 1e4 (iteration-count
//! step control) and at the default diagram settings (ln omega, contraction
//! step control) to 1000 and 1e4, stability and detection on.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Const, Vector4};
use nanoswim::analysis::*;
use nanoswim::continuation::*;
use std::hint::black_box;
use std::time::Duration;

#[path = "common/swimmer_setup.rs"]
mod swimmer_setup;
use swimmer_setup::{helical_start, setup};

fn bench(c: &mut Criterion) {
    let (sw, cs, bp) = setup();
    let (problem, start) = helical_start(&sw, &cs, &bp);
    let mut g = c.benchmark_group("swimmer");
    g.sample_size(20).measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));

    // Steps along the helical branch in one chart (restarted when the run ends).
    let mut cont = Continuation::from_start(&problem, &start, cs.clone()).unwrap();
    g.bench_function("continuation step (with stability)", |b| {
        b.iter(|| match cont.next_point() {
            Some(Ok(pt)) => black_box(pt.p),
            _ => {
                cont = Continuation::from_start(&problem, &start, cs.clone()).unwrap();
                0.0
            }
        })
    });

    // A point on the helical branch a little above omega_0.
    let run = Continuation::from_start(&problem, &start, ContinuationSettings { max_steps: 10, ..cs.clone() }).unwrap().run();
    let pt = run.points.last().unwrap();
    let (x, p): (Vector4<f64>, f64) = (pt.x, pt.p);
    g.bench_function("stability (linearize + counts)", |b| {
        b.iter(|| {
            let lin = linearize(&problem, black_box(&x), black_box(p));
            black_box(stability(&lin.fx, 1e-11).unwrap().n_unstable)
        })
    });
    g.bench_function("linearize (f, f_x, f_p; SwimmerProblem hook)", |b| b.iter(|| black_box(linearize(&problem, black_box(&x), black_box(p)).fx[(1, 0)])));
    g.bench_function("linearize, generic 5 Dual64 sweeps", |b| b.iter(|| black_box(<Const<4> as StateDim>::linearize(&problem, black_box(&x), black_box(p)).fx[(1, 0)])));
    g.bench_function("linearize by one DualSVec64<5> pass", |b| b.iter(|| black_box(<Const<4> as StateDim>::linearize_vector_dual(&problem, black_box(&x), black_box(p)).fx[(1, 0)])));
    g.bench_function("residual (f64)", |b| b.iter(|| black_box(problem.residual(black_box(&x), black_box(p))[0])));
    let lin = linearize(&problem, &x, p);
    g.bench_function("stability counts (4x4, Routh-Hurwitz path)", |b| b.iter(|| black_box(stability(black_box(&lin.fx), 1e-11).unwrap().n_unstable)));
    g.bench_function("eigenvalues (4x4)", |b| b.iter(|| black_box(stability(black_box(&lin.fx), 1e-11).unwrap().eigenvalues().unwrap()[0])));
    let dm = nalgebra::DMatrix::from_fn(4, 4, |i, j| lin.fx[(i, j)]);
    g.bench_function("balance (4x4, nalgebra Parlett-Reinsch)", |b| {
        b.iter(|| {
            let mut m = black_box(lin.fx);
            nalgebra::linalg::balancing::balance_parlett_reinsch(&mut m);
            black_box(m[(0, 0)])
        })
    });
    g.bench_function("eigenvalues (4x4, hqr only)", |b| b.iter(|| black_box(nanoswim::continuation::linalg::eigenvalues_hqr(black_box(&lin.fx)).unwrap()[0])));
    g.bench_function("eigenvalues (4x4, faer via Dyn)", |b| b.iter(|| black_box(<nalgebra::Dyn as StateDim>::eigenvalues(black_box(&dm)).unwrap()[0])));
    g.bench_function("eigenvalues (4x4, nalgebra Schur with Q)", |b| b.iter(|| black_box(nalgebra::Schur::try_new(black_box(lin.fx), f64::EPSILON, 800).unwrap().complex_eigenvalues()[0])));
    g.finish();

    let mut g = c.benchmark_group("swimmer branch");
    g.sample_size(10).measurement_time(Duration::from_secs(5)).warm_up_time(Duration::from_secs(1));
    let log = ContinuationSettings { parameter_map: ParameterMap::Log, ..cs.clone() };
    // the default diagram settings (ln omega, contraction step control), the
    // bounds of the setup
    let dflt = ContinuationSettings { p_min: cs.p_min, p_max: cs.p_max, ..DiagramSettings::default().continuation };
    assert_eq!(dflt, ContinuationSettings { step_control: StepControl::Contraction, ..log.clone() });
    let runs = [
        ("omega", &cs, 100.0),
        ("ln omega", &log, 100.0),
        ("ln omega", &log, 1000.0),
        ("ln omega", &log, 1e4),
        ("ln omega, contraction control (default)", &dflt, 1000.0),
        ("ln omega, contraction control (default)", &dflt, 1e4),
    ];
    for (name, base, omega_max) in runs {
        let cs = ContinuationSettings { p_max: omega_max, ..base.clone() };
        let n = continue_branch(&sw, bp.chart, start.clone(), &cs).unwrap().points.len();
        g.bench_function(format!("helical branch omega_0 -> {omega_max} in {name} (alpha = 1, {n} points)"), |b| {
            b.iter(|| {
                let br = continue_branch(&sw, bp.chart, start.clone(), &cs).unwrap();
                black_box(br.points.len())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
