//! Timing of one periodic-orbit continuation step (predictor, chord/Newton
//! corrector on the condensed collocation system, tangent, Floquet
//! multipliers, test functions), the second step after the start orbit (the
//! first carries no history: no curvature for the predictor, no evidence for
//! the chord):
//!
//! * the printed model's orbit family from its Hopf point at alpha = 0.4,
//!   NCOL = 4, at NTST = 20, 50 and 100 (the cost is linear in NTST);
//! * a textbook problem: the Brusselator (A = 1) family from its Hopf
//!   point at B = 2, NTST = 50, NCOL = 4;
//! * the data of `nanoswim paper`'s average-speed figure: the one-slip orbit
//!   family at the nominal physical parameters from 20 Hz down past its
//!   Neimark–Sacker point (14.5 Hz) and up to 300 Hz
//!   ([`nanoswim::report::asynchronous::one_slip_family`], NTST = 80).

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use nalgebra::{DefaultAllocator, Vector2};
use nanoswim::analysis::orbit::hopf_orbit_family;
use nanoswim::analysis::SwimmerProblem;
use nanoswim::continuation::periodic::{OrbitContinuation, OrbitSettings};
use nanoswim::continuation::{first_lyapunov_coefficient, Problem};
use nanoswim::model::{ModelVariant, Params, Swimmer};
use std::hint::black_box;

#[path = "../tests/common/problems.rs"]
#[allow(dead_code)]
mod problems;
use problems::Brusselator;

/// Time the second step after `start` (untimed: the start point itself and
/// the first step, so that the timed step has the history of a running
/// continuation: the previous point's matrix and the curvature predictor).
fn step<P: Problem>(b: &mut criterion::Bencher<'_>, pb: &P, start: &nanoswim::continuation::periodic::Orbit, settings: &OrbitSettings)
where
    DefaultAllocator: nanoswim::continuation::DimAllocator<P::N>,
{
    b.iter_batched(
        || {
            let mut cont = OrbitContinuation::from_orbit(pb, start, settings.clone()).unwrap();
            let _ = cont.next();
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
        let settings = OrbitSettings { ntst, ncol: 4, max_steps: 4, ds: 0.01, ds_max: 0.01, ..Default::default() };
        let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings.clone()).unwrap();
        let start = fam.orbits.last().unwrap();
        let nanoswim::analysis::orbit::OrbitChart::Exp(chart) = start.chart else { panic!("the Hopf family is written in the exponential chart") };
        let pb = SwimmerProblem::new(sw, chart);
        group.bench_function(format!("orbit step (swimmer, NTST {ntst}, NCOL 4, with multipliers)"), |b| {
            step(b, &pb, &start.orbit, &settings)
        });
    }
    // Brusselator (A = 1): Hopf point at B = 2, equilibrium (1, 2), omega = 1.
    let pb = Brusselator { a: 1.0 };
    let l1 = first_lyapunov_coefficient(&pb, &Vector2::new(1.0, 2.0), 2.0, 1.0).unwrap();
    let settings = OrbitSettings { ntst: 50, ncol: 4, max_steps: 4, ds: 0.01, ds_max: 0.01, ..Default::default() };
    let fam = OrbitContinuation::from_hopf(&pb, &Vector2::new(1.0, 2.0), 2.0, 1.0, Some(l1), 1e-2, settings.clone()).unwrap().run();
    let start = fam.points.last().unwrap().orbit.clone();
    group.bench_function("orbit step (Brusselator, NTST 50, NCOL 4, with multipliers)", |b| step(b, &pb, &start, &settings));
    group.finish();
    // the average-speed figure's orbit family (seconds per run: few samples)
    let pp = nanoswim::model::PhysicalParams::paper_nominal();
    let u = pp.units().unwrap();
    let sw20 = Swimmer::new(pp.to_params(20.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let start = nanoswim::analysis::asynchronous_motion(&sw20, &Default::default()).unwrap().orbit.unwrap();
    let mut group = c.benchmark_group("periodic_family");
    group.sample_size(10);
    group.bench_function("one-slip family 14.5-300 Hz (nominal, NTST 80, NCOL 4)", |b| {
        b.iter(|| black_box(nanoswim::report::asynchronous::one_slip_family(&sw20, &u, &start, 14.5, 300.0).unwrap().orbits.len()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
