//! Timing of one periodic-orbit continuation step (predictor, Newton on the
//! collocation system by sparse LU, tangent, Floquet multipliers, test
//! functions) on the printed model's orbit family from its Hopf point at
//! alpha = 0.4, NTST = 50, NCOL = 4.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use nanoswim::analysis::orbit::hopf_orbit_family;
use nanoswim::analysis::SwimmerProblem;
use nanoswim::continuation::periodic::{OrbitContinuation, OrbitSettings};
use nanoswim::model::{ModelVariant, Params, Swimmer};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let sw = Swimmer::new(Params::paper_simplified(0.4, 1.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let settings = OrbitSettings { ntst: 50, ncol: 4, max_steps: 3, ds: 0.01, ds_max: 0.01, ..Default::default() };
    let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings.clone()).unwrap();
    let start = fam.orbits.last().unwrap();
    let pb = SwimmerProblem::new(sw, start.chart);
    let mut group = c.benchmark_group("periodic");
    group.sample_size(20);
    group.bench_function("orbit step (swimmer, NTST 50, NCOL 4, with multipliers)", |b| {
        b.iter_batched(
            || OrbitContinuation::from_orbit(&pb, &start.orbit, settings.clone()).unwrap(),
            |mut cont| {
                let _ = cont.next();
                black_box(cont.next().unwrap().unwrap().orbit.period)
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
