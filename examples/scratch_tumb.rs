use nanoswim::analysis::*;
use nanoswim::model::*;
fn main() {
    let sw = Swimmer::first_principles(Params::slender(1.0, 1.0, 0.5, 0.0).unwrap()).unwrap();
    let w0 = nanoswim::branches::omega_0(&sw).unwrap().omega;
    let d = bifurcation_diagram(&sw, &DiagramSettings { omega_max: 10.0, ..DiagramSettings::default() }).unwrap();
    println!("closed {w0:.12} tumbling bp {:?}", d.omega_0.as_ref().map(|b| (b.point.omega, b.raw.located, b.raw.test_value)));
    for h in &d.helical { for b in &h.branch.bifurcations { println!("  helical bif {:?} w={:.12} located={} tv={:e} th={}", b.kind, b.point.omega, b.raw.located, b.raw.test_value, b.point.euler.theta); } }
    let c = conic_diagram(&sw, &ConicSettings { omega_start: 2.0*w0, omega_min: 0.05, omega_max: 10.0, ..ConicSettings::default() }).unwrap();
    for f in &c.families { for b in &f.branch.bifurcations { println!("  conic bif {:?} w={:.12} located={} tv={:e} th={}", b.kind, b.point.omega, b.raw.located, b.raw.test_value, b.point.euler.theta); } }
}
