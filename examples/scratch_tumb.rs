use nanoswim::analysis::*;
use nanoswim::model::*;
fn main() {
    let ph = PhysicalParams::paper_nominal();
    let u = ph.units().unwrap();
    let sw = Swimmer::first_principles(ph.to_params(1.0).unwrap()).unwrap();
    let d = bifurcation_diagram(&sw, &DiagramSettings { omega_max: 40.0, ..DiagramSettings::default() }).unwrap();
    println!("w0 {:?} Hz {:?}  tumb stop {:?}", d.omega_0.as_ref().map(|b| b.point.omega), d.omega_0.as_ref().map(|b| u.hz(b.point.omega)), d.tumbling.stop);
    for h in &d.helical { println!(" twin {} from {:.5} n={} stop={:?} first pts: {:?}", h.twin, h.from_omega, h.branch.points.len(), h.branch.stop, h.branch.points.iter().take(4).map(|p| (p.omega, p.delta, p.vz, p.n_unstable)).collect::<Vec<_>>());
      for b in &h.branch.bifurcations { println!("    {:?} w={:.5} ({:.3} Hz) d={:.4} {:?}->{:?} {:?}", b.kind, b.point.omega, u.hz(b.point.omega), b.point.delta, b.unstable_before, b.unstable_after, b.hopf); } }
    println!("step-out {:?}", d.step_out);
}
