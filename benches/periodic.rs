//! Timing of one periodic-orbit continuation step (predictor, chord/Newton
//! corrector on the condensed collocation system, tangent, Floquet
//! multipliers, test functions):
//!
//! * the printed model's orbit family from its Hopf point at alpha = 0.4,
//!   NCOL = 4, at NTST = 20, 50 and 100 (the cost is linear in NTST);
//! * a textbook problem: the Lorenz system's unstable family from the
//!   subcritical Hopf point at rho = 470/19, NTST = 50, NCOL = 4.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector3};
use nanoswim::analysis::orbit::hopf_orbit_family;
use nanoswim::analysis::SwimmerProblem;
use nanoswim::continuation::periodic::{OrbitContinuation, OrbitSettings};
use nanoswim::continuation::{first_lyapunov_coefficient, DualScalar, Problem};
use nanoswim::model::{ModelVariant, Params, Swimmer};
use std::hint::black_box;

/// Lorenz system, sigma = 10, b = 8/3, parameter rho.
struct Lorenz;
impl Problem for Lorenz {
    type N = Const<3>;
    fn dim(&self) -> Const<3> {
        Const::<3>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<3>>, rho: D) -> OVector<D, Const<3>>
    where
        DefaultAllocator: Allocator<Const<3>>,
    {
        let b = D::from(8.0 / 3.0);
        OVector::<D, Const<3>>::new((x[1] - x[0]) * 10.0, x[0] * (rho - x[2]) - x[1], x[0] * x[1] - b * x[2])
    }
}

/// Time one step after `start` (the start point itself is returned first, untimed work).
fn step<P: Problem>(b: &mut criterion::Bencher<'_>, pb: &P, start: &nanoswim::continuation::periodic::Orbit, settings: &OrbitSettings)
where
    DefaultAllocator: nanoswim::continuation::DimAllocator<P::N>,
{
    b.iter_batched(
        || {
            let mut cont = OrbitContinuation::from_orbit(pb, start, settings.clone()).unwrap();
            let _ = cont.next();
            cont
        },
        |mut cont| black_box(cont.next().unwrap().unwrap().orbit.period),
        BatchSize::SmallInput,
    )
}

fn bench(c: &mut Criterion) {
    let sw = Swimmer::new(Params::paper_simplified(0.4, 1.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let mut group = c.benchmark_group("periodic");
    group.sample_size(30);
    for ntst in [20usize, 50, 100] {
        let settings = OrbitSettings { ntst, ncol: 4, max_steps: 3, ds: 0.01, ds_max: 0.01, ..Default::default() };
        let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings.clone()).unwrap();
        let start = fam.orbits.last().unwrap();
        let pb = SwimmerProblem::new(sw, start.chart);
        group.bench_function(format!("orbit step (swimmer, NTST {ntst}, NCOL 4, with multipliers)"), |b| {
            step(b, &pb, &start.orbit, &settings)
        });
    }
    let rho_h: f64 = 470.0 / 19.0;
    let cc = (8.0 / 3.0 * (rho_h - 1.0)).sqrt();
    let x0 = Vector3::new(cc, cc, rho_h - 1.0);
    let omega = (1760.0f64 / 19.0).sqrt();
    let l1 = first_lyapunov_coefficient(&Lorenz, &x0, rho_h, omega).unwrap();
    let settings = OrbitSettings { ntst: 50, ncol: 4, max_steps: 3, ds: 0.05, ds_max: 0.05, ..Default::default() };
    let fam = OrbitContinuation::from_hopf(&Lorenz, &x0, rho_h, omega, Some(l1), 1e-2, settings.clone()).unwrap().run();
    let start = fam.points.last().unwrap().orbit.clone();
    group.bench_function("orbit step (Lorenz, NTST 50, NCOL 4, with multipliers)", |b| step(b, &Lorenz, &start, &settings));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
