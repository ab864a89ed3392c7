//! Timing of one continuation step (predictor, corrector, tangent, stability,
//! test functions) and of one stability evaluation on a 4-D fixed-size field,
//! and of one step on the dense `Dyn` path: 1-D Bratu at n = 10, 100, 400.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{allocator::Allocator, Const, DVector, DefaultAllocator, OVector, Vector4};
use nanoswim::continuation::*;
use std::hint::black_box;
use std::time::Duration;

#[allow(dead_code)]
#[path = "../tests/common/problems.rs"]
mod problems;
/// 1-D Bratu `u'' + λ e^u = 0` on (0, 1), `u(0) = u(1) = 0`, `n` interior
/// points (the dense `Dyn` path: LU and eigenvalues of an `n × n` matrix).
use problems::Bratu;

/// Steps along the lower Bratu branch from λ = 0 (restarted after its fold),
/// stability and all test functions on.
fn bratu_steps(c: &mut Criterion, n: usize) {
    let pr = Bratu { n };
    let s = || ContinuationSettings { ds: 0.1, ds_max: 0.4, max_steps: usize::MAX, ..ContinuationSettings::within(-0.1, 4.0) };
    let start = || Continuation::new(&pr, &DVector::zeros(n), 0.0, s()).unwrap();
    let mut cont = start();
    let mut g = c.benchmark_group("dense Dyn");
    g.sample_size(10).measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    g.bench_function(format!("continuation step 1-D Bratu n={n} (with stability)"), |b| {
        b.iter(|| match cont.next_point() {
            Some(Ok(pt)) if pt.tangent_p > 0.0 => black_box(pt.p),
            _ => {
                cont = start();
                0.0
            }
        })
    });
    g.finish();
}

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
    c.bench_function("stability (n=4, counts)", |b| b.iter(|| black_box(stability(black_box(&lin.fx), 0.0).unwrap().n_unstable)));
    c.bench_function("linearize (n=4, 5 Dual64 sweeps)", |b| {
        b.iter(|| black_box(linearize(&pr, black_box(&Vector4::new(0.3, 0.0, 0.05, 0.0)), 0.29).fx[(1, 0)]))
    });
    for n in [10, 100, 400] {
        bratu_steps(c, n);
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
