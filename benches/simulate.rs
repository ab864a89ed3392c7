//! One simulated field period at the paper's nominal parameters (20 Hz),
//! rotating and lab frames, default tolerances (rtol 1e-10, atol 1e-12).

use criterion::{criterion_group, criterion_main, Criterion};
use nanoswim::model::{ModelVariant, PhysicalParams, Swimmer};
use nanoswim::simulate::{integrate, Frame, IntegratorSettings, State};
use std::hint::black_box;

fn one_period(c: &mut Criterion) {
    let p = PhysicalParams::paper_nominal();
    let sw = Swimmer::new(p.to_params(20.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let period = 2.0 * std::f64::consts::PI / sw.params().omega;
    let s = IntegratorSettings::default();
    let start = State::paper_start();
    for frame in [Frame::Rotating, Frame::Lab] {
        c.bench_function(&format!("one field period, 20 Hz, {frame:?} frame"), |b| {
            b.iter(|| integrate(black_box(&sw), frame, black_box(&start), period, period / 32.0, &s).unwrap())
        });
    }
}

criterion_group!(benches, one_period);
criterion_main!(benches);
