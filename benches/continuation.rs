//! Timing of one continuation step (predictor, corrector, tangent, stability,
//! test functions) and of one stability evaluation on a 4-D fixed-size field.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector4};
use nanoswim::continuation::*;
use std::hint::black_box;

/// A damped pendulum coupled to a linear oscillator, forced by a constant torque p.
struct Field4;
impl Problem for Field4 {
    type N = Const<4>;
    fn dim(&self) -> Const<4> {
        Const::<4>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<4>>, p: D) -> OVector<D, Const<4>>
    where
        DefaultAllocator: Allocator<Const<4>>,
    {
        let s = x[0].sin();
        OVector::<D, Const<4>>::new(
            x[1],
            p - s - x[1] * 0.5 + x[2] * 0.1,
            x[3],
            -x[2] + s * 0.2 - x[3] * 0.5,
        )
    }
}

fn settings() -> ContinuationSettings {
    ContinuationSettings { ds: 0.02, ds_max: 0.05, max_steps: usize::MAX, ..ContinuationSettings::within(-1e6, 1e6) }
}

fn bench(c: &mut Criterion) {
    let pr = Field4;
    let x0 = Vector4::new(0.0, 0.0, 0.0, 0.0);
    let mut cont = Continuation::new(&pr, &x0, 0.0, settings()).unwrap();
    c.bench_function("continuation step (n=4, with stability)", |b| {
        b.iter(|| match cont.next_point() {
            Some(Ok(pt)) => black_box(pt.p),
            _ => {
                cont = Continuation::new(&pr, &x0, 0.0, settings()).unwrap();
                0.0
            }
        })
    });
    let lin = linearize(&pr, &Vector4::new(0.3, 0.0, 0.05, 0.0), 0.29);
    c.bench_function("stability (n=4 eigenvalues)", |b| b.iter(|| black_box(stability(black_box(&lin.fx), 0.0).unwrap().n_unstable)));
    c.bench_function("linearize (n=4, 5 Dual64 sweeps)", |b| {
        b.iter(|| black_box(linearize(&pr, black_box(&Vector4::new(0.3, 0.0, 0.05, 0.0)), 0.29).fx[(1, 0)]))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
