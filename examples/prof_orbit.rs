//! Driver for instruction counts of the periodic-orbit engine, repeatable
//! under load (the set-ups of `benches/periodic.rs`):
//!
//! ```text
//! valgrind --tool=callgrind target/release/examples/prof_orbit MODE N
//! ```
//!
//! `MODE N`: `none 0` (the family's set-up only, to subtract), `family N`
//! (N runs of the one-slip family 14.5-300 Hz at the nominal physical
//! parameters, NTST 80), `stepnone 0` / `step N` (the printed model's Hopf
//! family at alpha = 0.4, NTST 50: the set-up, then N times the second step
//! after its start). It prints the family's size and located points, or the
//! sum of the periods, to compare two code versions bit for bit.
use nanoswim::analysis::orbit::{hopf_orbit_family, OrbitChart};
use nanoswim::analysis::SwimmerProblem;
use nanoswim::continuation::periodic::{OrbitContinuation, OrbitSettings};
use nanoswim::model::{ModelVariant, Params, PhysicalParams, Swimmer};
use std::hint::black_box;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mode = a.get(1).map(|s| s.as_str()).unwrap_or("family");
    let n: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    match mode {
        "none" | "family" => {
            let pp = PhysicalParams::paper_nominal();
            let u = pp.units().unwrap();
            let sw20 = Swimmer::new(pp.to_params(20.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
            let start = nanoswim::analysis::asynchronous_motion(&sw20, &Default::default()).unwrap().orbit.unwrap();
            for _ in 0..n {
                let fam = nanoswim::report::asynchronous::one_slip_family(&sw20, &u, &start, 14.5, 300.0).unwrap();
                println!("orbits {} first {:.15e} last {:.15e}", black_box(fam.orbits.len()), fam.orbits[0].omega, fam.orbits.last().unwrap().omega);
                for b in &fam.bifurcations {
                    println!("  {:?} {:.15e} Hz", b.0, b.1);
                }
            }
        }
        "stepnone" | "step" => {
            let sw = Swimmer::new(Params::paper_simplified(0.4, 1.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
            let settings = OrbitSettings { ntst: 50, ncol: 4, max_steps: 4, ds: 0.01, ds_max: 0.01, ..Default::default() };
            let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings.clone()).unwrap();
            let start = fam.orbits.last().unwrap();
            let OrbitChart::Exp(chart) = start.chart else { panic!("the Hopf family is written in the exponential chart") };
            let pb = SwimmerProblem::new(sw, chart);
            let mut conts: Vec<_> = (0..n)
                .map(|_| {
                    let mut cont = OrbitContinuation::from_orbit(&pb, &start.orbit, settings.clone()).unwrap();
                    let _ = cont.next();
                    let _ = cont.next();
                    cont
                })
                .collect();
            if mode == "step" {
                let acc: f64 = conts.iter_mut().map(|c| c.next().unwrap().unwrap().orbit.period).sum();
                println!("period sum {acc:.15e}");
            }
        }
        _ => {}
    }
}
