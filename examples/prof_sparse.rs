//! Driver for instruction counts of the sparse path (the step loop of
//! `benches/sparse.rs`: default settings, restarted at λ = 0 after the
//! fold), repeatable under load:
//!
//! ```text
//! valgrind --tool=callgrind target/release/examples/prof_sparse MODE N
//! ```
//!
//! `MODE N`: `bratu1 N` (N steps of 1-D Bratu, n = 400, tridiagonal pattern
//! declared), `bratu1-detect N` (the same, pattern detected at every
//! restart), `bratu2 N` (2-D Bratu, N = 40), `none 0` (nothing, to subtract
//! the start-up). It prints the sum of the step parameters, to compare two
//! code versions bit for bit.
#[path = "../tests/sparse_common/mod.rs"]
mod sparse_common;
use nalgebra::DVector;
use nanoswim::continuation::sparse::*;
use nanoswim::continuation::*;
use sparse_common::{Bratu1, Bratu1Banded, Bratu2};

fn settings() -> ContinuationSettings {
    ContinuationSettings { ds: 0.1, ds_max: 0.5, p_min: -1.0, p_max: 8.0, max_steps: usize::MAX, ..Default::default() }
}

/// The sum of the parameters of `steps` points, restarting after the fold.
fn steps<P: SparseProblem>(pr: &P, n: usize, steps: usize) -> f64 {
    let krylov_dim = std::env::var("KRYLOV").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let start = || SparseContinuation::new(pr, &DVector::zeros(n), 0.0, settings(), SparseSettings { krylov_dim, ..Default::default() }).unwrap();
    let mut cont = start();
    let mut sum = 0.0;
    for _ in 0..steps {
        match cont.next_point() {
            Some(Ok(pt)) => {
                sum += pt.p;
                if pt.tangent_p < 0.0 {
                    cont = start();
                }
            }
            _ => cont = start(),
        }
    }
    sum
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mode = a.get(1).map(|s| s.as_str()).unwrap_or("bratu1");
    let n: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    let sum = match mode {
        "bratu1" => steps(&Bratu1Banded { n: 400 }, 400, n),
        "bratu1-detect" => steps(&Bratu1 { n: 400 }, 400, n),
        "bratu2" => steps(&Bratu2 { m: 40 }, 1600, n),
        "none" => 0.0,
        _ => panic!("unknown mode {mode}"),
    };
    println!("{mode} {n}: sum of p = {sum:.15e}");
}
