//! Two-parameter continuation on the swimmer: steps of the printed model's
//! step-out Hopf curve in (ln omega, ln alpha), and the whole omega_0(alpha)
//! curve over [1e-3, 1e3] and the a_3 homotopy's Hopf curve to omega = 500; the Jacobian of the augmented Hopf system in
//! closed form (`CurveSystem`'s `Problem::linearize`) against the nested
//! dual-number sweeps through its residual, and one engine step with each.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
#[path = "common/hopf_setup.rs"]
mod hopf_setup;
use hopf_setup::hopf_setup;
use nanoswim::analysis::{a3_homotopy, omega0_curve, AlphaProblem, SwimmerCurveSettings};
use nanoswim::continuation::codim2::{CurveContinuation, CurveKind, CurveSystem};
use nalgebra::{DefaultAllocator, DVector, Dyn, OVector};
use nanoswim::continuation::derivatives::linearize_sweeps;
use nanoswim::continuation::{Continuation, ContinuationSettings, Detection, DualScalar, Problem};
use nanoswim::model::{ModelVariant, Params, Swimmer};
use std::hint::black_box;

const STEPS: usize = 10;

/// The augmented system with the default Jacobian: nested dual sweeps
/// through its residual (the comparison for the closed form).
struct Nested<'s, 'a>(&'s CurveSystem<'a, AlphaProblem>);

impl Problem for Nested<'_, '_> {
    type N = Dyn;
    fn dim(&self) -> Dyn {
        self.0.dim()
    }
    fn residual<D: DualScalar>(&self, z: &OVector<D, Dyn>, p: D) -> OVector<D, Dyn>
    where
        DefaultAllocator: nalgebra::allocator::Allocator<Dyn>,
    {
        self.0.residual(z, p)
    }
}

/// `STEPS` steps of the engine alone on an augmented system (no test
/// functions, no border refresh).
fn engine_steps<P: Problem<N = Dyn>>(c: &mut Criterion, name: &str, problem: &P, z0: &DVector<f64>, p2: f64, cs: &ContinuationSettings) {
    c.bench_function(name, |b| {
        b.iter_batched(
            || Continuation::new(problem, z0, p2, cs.clone()).unwrap(),
            |mut it| {
                for _ in 0..=STEPS {
                    black_box(it.next_point().unwrap().unwrap().p);
                }
            },
            BatchSize::SmallInput,
        )
    });
}

fn bench(c: &mut Criterion) {
    let (sw, problem, start, s) = hopf_setup();
    let sys = CurveSystem::new(&problem, CurveKind::Hopf).unwrap();
    let z0: DVector<f64> = sys.pack(&start.x, start.p1, start.omega);
    sys.init_borders(z0.as_slice(), start.p2);
    sys.refresh_borders(z0.as_slice(), start.p2);
    c.bench_function("hopf system Jacobian, closed form (swimmer)", |b| b.iter(|| black_box(sys.linearize(black_box(&z0), start.p2).fx[(4, 0)])));
    let nested = Nested(&sys);
    c.bench_function("hopf system Jacobian, nested dual sweeps (swimmer)", |b| b.iter(|| black_box(linearize_sweeps(&nested, black_box(&z0), start.p2).fx[(4, 0)])));
    let cs = ContinuationSettings {
        detect: Detection { stability: false, fold: false, branch_point: false, hopf: false },
        ..s.continuation.clone()
    };
    engine_steps(c, "hopf system, 10 engine steps, closed-form Jacobian", &sys, &z0, start.p2, &cs);
    engine_steps(c, "hopf system, 10 engine steps, nested dual Jacobian", &nested, &z0, start.p2, &cs);
    for (name, lyap) in [("hopf curve, 10 steps (swimmer, with l1)", true), ("hopf curve, 10 steps (swimmer, no codim-2 tests)", false)] {
        let mut st = s.clone();
        st.lyapunov = lyap;
        st.detect_codim2 = lyap;
        c.bench_function(name, |b| {
            b.iter_batched(
                || {
                    let mut it = CurveContinuation::new(&sys, &start, st.clone()).unwrap();
                    it.next_step(); // the start point
                    it
                },
                |mut it| {
                    for _ in 0..STEPS {
                        black_box(it.next_step().unwrap().unwrap().point.p2);
                    }
                },
                BatchSize::SmallInput,
            )
        });
    }
    let fp = Swimmer::new(Params::paper_simplified(1.0, 1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let mut g = c.benchmark_group("omega0");
    g.sample_size(10);
    g.bench_function("omega_0(alpha) whole curve over [1e-3, 1e3]", |b| {
        b.iter(|| black_box(omega0_curve(&fp, &SwimmerCurveSettings::new(1e-3, 1e3)).unwrap().points.len()))
    });
    // the printed model's Hopf step-out through the a_3 homotopy, t = 1 down to omega = 500
    g.bench_function("a3 homotopy whole Hopf curve to omega = 500", |b| b.iter(|| black_box(a3_homotopy(&sw, &[], 500.0).unwrap().points.len())));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
