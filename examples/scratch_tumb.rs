use nanoswim::analysis::*;
use nanoswim::model::*;
fn main() {
    let sw = Swimmer::first_principles(Params::slender(1.0, 1.0, 2.0, 0.0).unwrap()).unwrap();
    let w0 = nanoswim::branches::omega_0(&sw).unwrap().omega;
    let c = conic_diagram(&sw, &ConicSettings { omega_start: 2.0*w0, omega_min: 0.05, omega_max: 10.0, ..ConicSettings::default() }).unwrap();
    println!("w0 {w0:.12}");
    for f in &c.families { println!("fam closed {} stops {:?}", f.branch.closed, f.stops); for b in &f.branch.bifurcations { println!("  conic bif {:?} w={:.12} located={} tv={:e} th={}", b.kind, b.point.omega, b.raw.located, b.raw.test_value, b.point.euler.theta); } }
}
