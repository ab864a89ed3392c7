//! Driver for instruction counts of steps on the printed model's Hopf
//! step-out curve in `(ln omega, ln alpha)` (the setup of
//! `benches/codim2.rs`: alpha = 0.4, ds = ds_max = 0.02), repeatable under load:
//!
//! ```text
//! valgrind --tool=callgrind target/release/examples/prof_hopfcurve MODE N
//! ```
//!
//! `MODE N`: `none 0` (the setup only, to subtract), `steps N` (N curve
//! steps without the codimension-two tests, restarted from the start after
//! every 10, as the bench), `lyap N` (the same with `l1` and the
//! codimension-two tests), `jac N` (N closed-form Jacobians of the augmented
//! system). It prints the sum of the steps' `p2` to compare two code
//! versions.
#[path = "../benches/common/hopf_setup.rs"]
mod hopf_setup;
use hopf_setup::hopf_setup;
use nanoswim::continuation::codim2::{CurveContinuation, CurveKind, CurveSystem};
use nanoswim::continuation::Problem;
use nalgebra::DVector;
use std::hint::black_box;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mode = a.get(1).map(|s| s.as_str()).unwrap_or("steps");
    let n: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    let (_sw, problem, start, mut s) = hopf_setup();
    let sys = CurveSystem::new(&problem, CurveKind::Hopf).unwrap();
    let mut acc = 0.0;
    match mode {
        "none" => {}
        "jac" => {
            let z0: DVector<f64> = sys.pack(&start.x, start.p1, start.omega);
            sys.init_borders(z0.as_slice(), start.p2);
            sys.refresh_borders(z0.as_slice(), start.p2);
            for _ in 0..n {
                acc += black_box(sys.linearize(black_box(&z0), start.p2).fx[(4, 0)]);
            }
        }
        "steps" | "lyap" => {
            s.lyapunov = mode == "lyap";
            s.detect_codim2 = mode == "lyap";
            let mut done = 0;
            while done < n {
                let mut it = CurveContinuation::new(&sys, &start, s.clone()).unwrap();
                it.next_step(); // the start point
                for _ in 0..10.min(n - done) {
                    acc += it.next_step().unwrap().unwrap().point.p2;
                    done += 1;
                }
            }
        }
        _ => panic!("unknown mode {mode}"),
    }
    println!("acc {acc:.15e}");
}
