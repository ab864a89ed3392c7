use nanoswim::analysis::*;
use nanoswim::model::*;
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let wmax = args.get(0).copied().unwrap_or(100.0);
    for variant in ModelVariant::ALL {
        for &alpha in &[0.266f64, 0.4, 1.0, 2.0] {
            let sw = Swimmer::new(Params::paper_simplified(alpha, 0.1).unwrap(), variant).unwrap();
            let mut s = DiagramSettings::default(); s.omega_max = wmax;
            let t = std::time::Instant::now();
            let d = bifurcation_diagram(&sw, &s).unwrap();
            println!("{:?} alpha={alpha}: w0={:?} stepout={:?} limit={:.2} tumb pts={} stop={:?} ({:?})", variant, d.omega_0.as_ref().map(|b| b.point.omega), d.step_out, d.search_limit, d.tumbling.points.len(), d.tumbling.stop, t.elapsed());
            for h in &d.helical { println!("   helical twin {} from {:.5}: n={} charts={} stop={:?} last w={:.3} bifs={:?}", h.twin, h.from_omega, h.branch.points.len(), h.branch.charts, h.branch.stop, h.branch.points.last().unwrap().omega, h.branch.bifurcations.iter().map(|b| (b.kind, (b.point.omega*1e4).round()/1e4, b.unstable_before, b.unstable_after)).collect::<Vec<_>>()); }
            for b in &d.tumbling.bifurcations { println!("   tumb {:?} w={:.6} d={:.4} {:?}->{:?}", b.kind, b.point.omega, b.point.delta, b.unstable_before, b.unstable_after); }
        }
    }
}
