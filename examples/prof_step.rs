//! Driver for instruction counts of the engine on the swimmer (the setup of
//! `benches/swimmer.rs`: alpha = 1, simplified parameters, first principles,
//! the stable helical branch from omega_0), repeatable under load:
//!
//! ```text
//! valgrind --tool=callgrind target/release/examples/prof_step MODE N
//! ```
//!
//! `MODE N`: `none 0` (the setup only, to subtract), `step N` (N steps,
//! restarted at the end of the first chart), `branch100 N` (N whole branches
//! to omega = 100 in omega), `branch1000 N` / `branch1e4 N` (in ln omega),
//! `branch1000c N` / `branch1e4c N` (ln omega, contraction step control: the
//! default diagram settings),
//! `branch1000lc N` (omega, contraction step control); a branch mode runs
//! N + 1 branches. It prints the sum of the step parameters or the end of the
//! branch, to compare two code versions bit for bit.
#[path = "../benches/common/swimmer_setup.rs"]
mod swimmer_setup;
use swimmer_setup::{helical_start, setup};
use nanoswim::analysis::*;
use nanoswim::continuation::*;
use std::hint::black_box;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mode = a.get(1).map(|s| s.as_str()).unwrap_or("step");
    let n: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let (sw, cs, bp) = setup();
    let (problem, start) = helical_start(&sw, &cs, &bp);
    let log = ContinuationSettings { parameter_map: ParameterMap::Log, ..cs.clone() };
    match mode {
        "step" => {
            let mut cont = Continuation::from_start(&problem, &start, cs.clone()).unwrap();
            let mut acc = 0.0;
            let mut restarts = 0;
            for _ in 0..n {
                match cont.next_point() {
                    Some(Ok(pt)) => acc += pt.p,
                    _ => {
                        restarts += 1;
                        cont = Continuation::from_start(&problem, &start, cs.clone()).unwrap();
                    }
                }
            }
            println!("acc {acc:.15e} restarts {restarts}");
        }
        "branch1000" | "branch1e4" | "branch100" | "branch1000c" | "branch1e4c" | "branch1000lc" => {
            let logc = ContinuationSettings { step_control: StepControl::Contraction, ..log.clone() };
            let linc = ContinuationSettings { step_control: StepControl::Contraction, ..cs.clone() };
            let (base, omax) = match mode {
                "branch1000" => (&log, 1000.0),
                "branch1e4" => (&log, 1e4),
                "branch1000c" => (&logc, 1000.0),
                "branch1e4c" => (&logc, 1e4),
                "branch1000lc" => (&linc, 1000.0),
                _ => (&cs, 100.0),
            };
            let cs = ContinuationSettings { p_max: omax, ..base.clone() };
            let mut len = 0;
            for _ in 0..n {
                let br = continue_branch(&sw, bp.chart, start.clone(), &cs).unwrap();
                len = black_box(br.points.len());
            }
            let br = continue_branch(&sw, bp.chart, start.clone(), &cs).unwrap();
            println!("points {len} last p {:.15e} bifs {}", br.points.last().unwrap().omega, br.bifurcations.len());
            for b in &br.bifurcations { println!("  {:?} omega {:.15e}", b.kind, b.point.omega); }
        }
        _ => {}
    }
}
