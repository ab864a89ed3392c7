use nanoswim::analysis::SwimmerProblem;
use nanoswim::continuation::*;
use nanoswim::model::*;
use nalgebra::Vector4;
fn main() {
    for variant in ModelVariant::ALL {
    for &alpha in &[0.4f64, 1.0] {
        let sw = Swimmer::new(Params::paper_simplified(alpha, 0.1).unwrap(), variant).unwrap();
        let prob = SwimmerProblem::new(sw, ExpChart::planar());
        let w0 = 0.1;
        let d0 = 2.0 * w0 / (3.0 * alpha);
        let x0 = Vector4::new(0.0, 0.0, (w0 * 4.0 / 3.0f64).asin(), d0);
        let mut s = ContinuationSettings::default();
        s.p_max = 30.0; s.ds = 0.01; s.ds_max = 0.2; s.max_steps = 2000;
        let br = continuation(&prob, &x0, w0, s.clone()).unwrap();
        println!("{:?} alpha={alpha} stop={:?} npts={} last p={}", variant, br.stop_reason, br.points.len(), br.points.last().unwrap().p);
        for b in &br.bifurcations { println!("  {:?} p={:.10} x={:?} unst {:?}->{:?}", b.kind, b.p, b.x.as_slice(), b.unstable_before, b.unstable_after); }
        // switch at first BP
        if let Some(bp) = br.bifurcations.iter().find(|b| b.kind == BifurcationKind::BranchPoint) {
            for side in [Side::Positive, Side::Negative] {
                match switch_branch(&prob, bp, &s, side) {
                    Ok(start) => {
                        let mut s2 = s.clone(); s2.p_max = 200.0; s2.max_steps=3000;
                        match Continuation::from_start(&prob, &start, s2) { Ok(c) => {
                            let b2 = c.run();
                            println!("  helical {:?}: stop={:?} n={} last p={:.3} x={:?}", side, b2.stop_reason, b2.points.len(), b2.points.last().unwrap().p, b2.points.last().unwrap().x.as_slice());
                            for b in &b2.bifurcations { println!("     {:?} p={:.10} unst {:?}->{:?} hopf {:?}", b.kind, b.p, b.unstable_before, b.unstable_after, b.hopf); }
                            let mut prev = None;
                            for pt in b2.points.iter() { let st = pt.stability.as_ref().unwrap(); if Some(st.n_unstable) != prev { println!("       p={:.4} nunst={} ev={:?}", pt.p, st.n_unstable, st.eigenvalues.as_slice()); prev=Some(st.n_unstable);} }
                        } Err(e) => println!("  start err {e}") }
                    }
                    Err(e) => println!("  switch err {e}"),
                }
            }
        }
    }}
}
