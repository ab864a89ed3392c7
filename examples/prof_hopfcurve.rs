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
use nanoswim::analysis::{bifurcation_diagram, AlphaProblem, DiagramSettings};
use nanoswim::continuation::codim2::{CurveContinuation, CurveKind, CurveSettings, CurveStart, CurveSystem, Problem2};
use nanoswim::continuation::{BifurcationKind, DualScalar, Problem};
use nanoswim::model::{ModelVariant, Params, Swimmer};
use nalgebra::DVector;
use std::hint::black_box;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mode = a.get(1).map(|s| s.as_str()).unwrap_or("steps");
    let n: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    let alpha = 0.4;
    let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let d = bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap();
    let w = d.step_out.omega().unwrap();
    let bif = d
        .stable_helical()
        .unwrap()
        .branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Hopf)
        .min_by(|a, b| (a.point.omega - w).abs().total_cmp(&(b.point.omega - w).abs()))
        .unwrap()
        .clone();
    let problem = AlphaProblem::new(&sw, bif.chart).unwrap();
    let sys = CurveSystem::new(&problem, CurveKind::Hopf).unwrap();
    let start = CurveStart { x: bif.raw.x, p1: bif.raw.p.ln(), p2: alpha.ln(), omega: bif.hopf.unwrap().omega };
    let mut s = CurveSettings::default();
    s.continuation.ds = 0.02;
    s.continuation.ds_max = 0.02;
    (s.continuation.p_min, s.continuation.p_max) = (0.01f64.ln(), 100f64.ln());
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
        "cmp" => {
            struct NoJac<'a>(&'a AlphaProblem);
            impl Problem2 for NoJac<'_> {
                type N = nalgebra::Const<4>;
                fn dim(&self) -> nalgebra::Const<4> {
                    nalgebra::Const::<4>
                }
                fn residual2<D: DualScalar>(&self, x: &nalgebra::Vector4<D>, p1: D, p2: D) -> nalgebra::Vector4<D> {
                    self.0.residual2(x, p1, p2)
                }
            }
            let nj = NoJac(&problem);
            let sys2 = CurveSystem::new(&nj, CurveKind::Hopf).unwrap();
            let z0: DVector<f64> = sys.pack(&start.x, start.p1, start.omega);
            sys.init_borders(z0.as_slice(), start.p2);
            sys2.init_borders(z0.as_slice(), start.p2);
            let z = z0.map_with_location(|i, _, v| v + 1e-3 * (1.0 + i as f64));
            let a = sys.linearize(&z, start.p2);
            let b = sys2.linearize(&z, start.p2);
            println!("{}{}{}{}", a.fx, b.fx, a.fp, b.fp);
            let (fa, ja) = problem.jacobian2(&start.x, start.p1, start.p2).unwrap();
            let lin = nanoswim::continuation::derivatives::linearize_sweeps(&nanoswim::continuation::codim2::Freeze::first(&problem, start.p2), &start.x, start.p1);
            println!("{fa}{:?}\n{}{}", ja, lin.fx, lin.fp);
        }
        _ => panic!("unknown mode {mode}"),
    }
    println!("acc {acc:.15e}");
}
