use nanoswim::analysis::*;
use nanoswim::model::*;
fn main() {
    let phys = PhysicalParams { h: 0.2, ..PhysicalParams::paper_nominal() };
    let units = phys.units().unwrap();
    let sw = Swimmer::first_principles(phys.to_params(1.0).unwrap()).unwrap();
    let cs = ConicSettings { omega_start: units.omega(2.0), omega_min: units.omega(0.2), omega_max: units.omega(40.0), ..ConicSettings::default() };
    let cd = conic_diagram(&sw, &cs).unwrap();
    for f in &cd.families { 
        let mut runs = vec![]; let mut prev = None;
        for p in &f.branch.points { let s = p.stable(); if Some(s) != prev { runs.push(format!("{}@{:.3}Hz(d={:.3})", if s {"S"} else {"U"}, units.hz(p.omega), p.delta)); prev = Some(s);} }
        println!("{} n={} range {:.3}-{:.3} Hz: {}", f.label, f.branch.points.len(), units.hz(f.omega_range().0), units.hz(f.omega_range().1), runs.join(" "));
        println!("   stops {:?}", f.stops);
    }
    for r in &cd.roots { println!("root {:?}", (r.family, r.error.as_ref().map(|e| e.to_string()))); }
}
