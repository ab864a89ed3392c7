//! The sparse continuation path on discretised PDEs: one step (predictor,
//! chord corrector, tangent, shift-invert eigenvalues, test functions) on
//! 2-D Bratu at N = 40 and N = 100 and on 1-D Bratu at n = 400 (its
//! tridiagonal pattern declared, and once detected at every restart), and the
//! whole 2-D Bratu branch at N = 40 from λ = 0 to its fold.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DVector;
use nanoswim::continuation::sparse::*;
use nanoswim::continuation::*;
use std::hint::black_box;
use std::time::Duration;

#[path = "../tests/sparse_common/mod.rs"]
mod sparse_common;
use sparse_common::{Bratu1, Bratu1Banded, Bratu2};

fn settings() -> ContinuationSettings {
    ContinuationSettings { ds: 0.1, ds_max: 0.5, p_min: -1.0, p_max: 8.0, max_steps: usize::MAX, ..Default::default() }
}

/// Time `next_point` along the branch, restarting from λ = 0 after the fold.
fn steps<P: SparseProblem>(c: &mut Criterion, name: &str, pr: &P, n: usize) {
    steps_with(c, name, || SparseContinuation::new(pr, &DVector::zeros(n), 0.0, settings(), SparseSettings::default()).unwrap());
}

/// [`steps`] for runs made by `start`.
fn steps_with<'a, P: SparseProblem + 'a>(c: &mut Criterion, name: &str, start: impl Fn() -> SparseContinuation<'a, P>) {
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
    steps(c, "sparse step 1-D Bratu n=400 (with stability)", &Bratu1Banded { n: 400 }, 400);
    steps(c, "sparse step 1-D Bratu n=400 (with stability, pattern detected)", &Bratu1 { n: 400 }, 400);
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

/// One step without stability on 2-D Bratu N = 40: sparse LU against the
/// matrix-free mode (GMRES, sparse LU preconditioner), restarting after the fold.
fn bench_matrix_free(c: &mut Criterion) {
    let pr = Bratu2 { m: 40 };
    let n = 1600;
    let mut s = settings();
    s.detect = Detection { stability: false, hopf: false, branch_point: false, ..s.detect };
    steps_with(c, "sparse LU step 2-D Bratu N=40 (no stability)", || SparseContinuation::new(&pr, &DVector::zeros(n), 0.0, s.clone(), SparseSettings::default()).unwrap());
    steps_with(c, "matrix-free step 2-D Bratu N=40 (no stability)", || {
        SparseContinuation::matrix_free(&pr, &DVector::zeros(n), 0.0, s.clone(), GmresSettings::default(), Box::new(SparseLuPreconditioner::new())).unwrap()
    });
}

fn bench_large(c: &mut Criterion) {
    steps(c, "sparse step 2-D Bratu N=100 (with stability)", &Bratu2 { m: 100 }, 10_000);
}

criterion_group! {
    name = small;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(5)).warm_up_time(Duration::from_secs(1));
    targets = bench, bench_matrix_free
}
criterion_group! {
    name = large;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(1));
    targets = bench_large
}
criterion_main!(small, large);
