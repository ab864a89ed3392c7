//! The sparse continuation path on discretised PDEs: one step (predictor,
//! chord corrector, tangent, shift-invert eigenvalues, test functions) on
//! 2-D Bratu at N = 40 and N = 100 and on 1-D Bratu at n = 400, and the
//! whole 2-D Bratu branch at N = 40 from λ = 0 to its fold.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DVector;
use nanoswim::continuation::sparse::*;
use nanoswim::continuation::*;
use std::hint::black_box;
use std::time::Duration;

#[path = "../tests/sparse_common/mod.rs"]
mod sparse_common;
use sparse_common::{Bratu1, Bratu2};

fn settings() -> ContinuationSettings {
    ContinuationSettings { ds: 0.1, ds_max: 0.5, p_min: -1.0, p_max: 8.0, max_steps: usize::MAX, ..Default::default() }
}

/// Time `next_point` along the branch, restarting from λ = 0 after the fold.
fn steps<P: SparseProblem>(c: &mut Criterion, name: &str, pr: &P, n: usize) {
    let start = || SparseContinuation::new(pr, &DVector::zeros(n), 0.0, settings(), SparseSettings::default()).unwrap();
    let mut cont = start();
    c.bench_function(name, |b| {
        b.iter(|| match cont.next_point() {
            Some(Ok(pt)) => {
                if pt.tangent_p < 0.0 {
                    cont = start();
                }
                black_box(pt.p)
            }
            _ => {
                cont = start();
                0.0
            }
        })
    });
}

fn bench(c: &mut Criterion) {
    steps(c, "sparse step 1-D Bratu n=400 (with stability)", &Bratu1 { n: 400 }, 400);
    steps(c, "sparse step 2-D Bratu N=40 (with stability)", &Bratu2 { m: 40 }, 1600);
    let pr = Bratu2 { m: 40 };
    c.bench_function("sparse 2-D Bratu N=40 from 0 to the fold", |b| {
        b.iter(|| {
            let run = SparseContinuation::new(&pr, &DVector::zeros(1600), 0.0, settings(), SparseSettings::default()).unwrap();
            let mut fold = f64::NAN;
            for r in run {
                let pt = r.unwrap();
                if let Some(f) = pt.bifurcations.iter().find(|b| b.kind == BifurcationKind::Fold) {
                    fold = f.p;
                    break;
                }
            }
            black_box(fold)
        })
    });
}

fn bench_large(c: &mut Criterion) {
    steps(c, "sparse step 2-D Bratu N=100 (with stability)", &Bratu2 { m: 100 }, 10_000);
}

criterion_group! {
    name = small;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(5)).warm_up_time(Duration::from_secs(1));
    targets = bench
}
criterion_group! {
    name = large;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(1));
    targets = bench_large
}
criterion_main!(small, large);
