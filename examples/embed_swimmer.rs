//! Embed the swimmer analysis in your own program: physical parameters in,
//! `omega_0`, step-out and best speed out, in Hz and um/s.
//! Run: `cargo run --release --example embed_swimmer`
use nanoswim::analysis::{bifurcation_diagram, conic_diagram, ConicSettings, DiagramSettings, StepOut, SwimmerPoint};
use nanoswim::continuation::StopReason;
use nanoswim::model::{PhysicalParams, Swimmer, Units};

/// Fastest stable point: (|V_z| um/s, f Hz).
fn v_max<'a>(points: impl Iterator<Item = &'a SwimmerPoint>, u: &Units) -> Option<(f64, f64)> {
    points.filter(|p| p.stable()).map(|p| (u.um_per_s(p.vz.abs()), u.hz(p.omega))).max_by(|a, b| a.0.total_cmp(&b.0))
}

fn print_step_out(s: &StepOut, u: &Units) {
    match s {
        StepOut::NotFound { search_limit } => println!("step-out: none up to {:.4} Hz", u.hz(*search_limit)),
        _ => println!("step-out: {} at {:.4} Hz", s.kind(), u.hz(s.omega().unwrap_or(f64::NAN))),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let phys = PhysicalParams::paper_nominal();
    let units = phys.units()?;
    let sw = Swimmer::first_principles(phys.to_params(1.0)?)?; // its omega is replaced by the continuation parameter
    println!("t_m = {:.6e} s, alpha = {:.6}", units.t_m, phys.alpha());
    let settings = DiagramSettings { omega_max: units.omega(40.0), ..DiagramSettings::default() };
    let d = bifurcation_diagram(&sw, &settings)?;
    match &d.omega_0 {
        Some(b) => println!("omega_0 = {:.6} Hz (omega = {:.6})", units.hz(b.point.omega), b.point.omega),
        None => println!("omega_0: not found (tumbling stop: {:?})", d.tumbling.stop),
    }
    print_step_out(&d.step_out, &units);
    for h in d.helical.iter().filter(|h| matches!(h.branch.stop, StopReason::Error(_))) {
        let last = h.branch.points.last().map_or(f64::NAN, |p| units.hz(p.omega));
        println!("note: a helical branch (twin {:+}) stopped early at {last:.4} Hz: {:?}", h.twin, h.branch.stop);
    }
    // both mirror twins have the same |V_z| at h = 0: take the stable points of every helical branch
    match v_max(d.helical.iter().flat_map(|h| h.branch.points.iter().skip(1)), &units) {
        Some((v, f)) => println!("V_max = {v:.4} um/s at {f:.4} Hz"),
        None => println!("V_max: no stable helical point computed"),
    }
    // an axial field h = 0.2: no planar tumbling, start from the closed-form helical roots
    let conic = PhysicalParams { h: 0.2, ..phys };
    let sw = Swimmer::first_principles(conic.to_params(1.0)?)?;
    let cs = ConicSettings { omega_start: units.omega(2.0), omega_min: units.omega(0.2), omega_max: units.omega(40.0), ..ConicSettings::default() };
    let cd = conic_diagram(&sw, &cs)?;
    println!("h = 0.2: {} families, {} stable somewhere", cd.families.len(), cd.stable_families().count());
    for f in cd.stable_families() {
        print!("  [{}] ", f.label);
        if let Some((v, fz)) = v_max(f.branch.points.iter(), &units) { print!("V_max = {v:.4} um/s at {fz:.4} Hz; ") }
        if let Some(s) = &f.step_out { print_step_out(s, &units) } else { println!() }
    }
    Ok(())
}
