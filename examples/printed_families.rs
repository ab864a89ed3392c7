//! The printed model's Hopf-born orbit families (alpha = 0.4, 1, 0.05),
//! continued from the Hopf step-out until they end; one line per orbit.
//!
//! `cargo run --release --example printed_families [alpha] [max_steps] [ntst]`

use nanoswim::analysis::orbit::{continue_orbit_family, hopf_orbit_family, SwimmerOrbit};
use nanoswim::analysis::{asynchronous_motion, AsynchronousSettings};
use nanoswim::continuation::periodic::{CycleBifurcation, OrbitSettings};
use nanoswim::continuation::Direction;
use nanoswim::model::{ModelVariant, Params, Swimmer};

fn line(o: &SwimmerOrbit) -> String {
    let mu: Vec<String> = o
        .multipliers
        .iter()
        .map(|m| format!("{:.6}{:+.6}i", m.re, m.im))
        .collect();
    let umax = o
        .orbit
        .time_series()
        .iter()
        .map(|(_, x)| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt())
        .fold(0.0, f64::max);
    format!(
        "|u|max {umax:.4} omega {:.9} T {:.6} slips {} delta [{:.4}, {:.4}] theta [{:.4}, {:.4}] vz {:.6e} stable {} triv {:.1e} mu {}",
        o.omega, o.period, o.slips, o.delta_range.0, o.delta_range.1, o.theta_range.0, o.theta_range.1, o.mean_vz, o.stable, o.trivial_multiplier_error, mu.join(" ")
    )
}

/// One line per located bifurcation of cycles.
fn bifurcations(bifs: &[CycleBifurcation], indent: &str) {
    for b in bifs {
        let mu = b
            .multipliers
            .as_ref()
            .map(|m| format!("{:?}", m.nontrivial))
            .unwrap_or_default();
        println!(
            "{indent}BIF {:?} at omega {:.10} T {:.6} located {} err {:.1e} step {} mu {mu}",
            b.kind, b.orbit.p, b.orbit.period, b.located, b.location_error, b.step
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let alphas: Vec<f64> = if args.len() > 1 {
        vec![args[1].parse().unwrap()]
    } else {
        vec![0.4, 1.0, 0.05]
    };
    let steps: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(200);
    let ntst: usize = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(40);
    for alpha in alphas {
        let sw = Swimmer::new(
            Params::paper_simplified(alpha, 1.0).unwrap(),
            ModelVariant::PaperPrinted,
        )
        .unwrap();
        let settings = OrbitSettings {
            ntst,
            ncol: 4,
            max_steps: steps,
            ds: 0.01,
            ds_max: 0.2,
            p_min: 0.0,
            period_max: 1e4,
            adapt_every: 5,
            ..Default::default()
        };
        let t0 = std::time::Instant::now();
        let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings).unwrap();
        println!(
            "alpha {alpha}: omega_s {:.9} omega_H {:.6} l1 {:?} ({} orbits, {:.2?})",
            fam.omega_s,
            fam.hopf.omega,
            fam.hopf.l1,
            fam.orbits.len(),
            t0.elapsed()
        );
        for o in &fam.orbits {
            println!("  {}", line(o));
        }
        bifurcations(&fam.bifurcations, "  ");
        println!("  stop: {:?}", fam.stop);
        if fam.hopf.l1.unwrap() > 0.0 {
            // hard step-out: the one-slip orbit just above omega_s, continued both ways
            let mut found = None;
            for f in [1.02, 1.05, 1.1, 1.2, 1.5, 2.0, 3.0, 5.0, 10.0] {
                let w0 = fam.omega_s * f;
                let m = asynchronous_motion(
                    &sw.with_omega(w0).unwrap(),
                    &AsynchronousSettings::default(),
                )
                .unwrap();
                println!(
                    "  async at omega {w0:.6}: {:?} {} sampled {:?}",
                    m.kind, m.reason, m.sampled
                );
                if let Some(o) = m.orbit {
                    if o.slips >= 1 && o.trivial_multiplier_error < 1e-6 {
                        found = Some(o);
                        break;
                    }
                }
            }
            let Some(o) = found else { continue };
            println!("  {}", line(&o));
            for dir in [Direction::Backward, Direction::Forward] {
                let st = OrbitSettings {
                    ntst,
                    ncol: 4,
                    max_steps: steps,
                    ds: 0.01,
                    ds_max: 2.0,
                    p_min: 0.0,
                    p_max: 1000.0,
                    adapt_every: 5,
                    direction: dir,
                    ..Default::default()
                };
                let t0 = std::time::Instant::now();
                let f = match continue_orbit_family(&sw, &o, st) {
                    Ok(f) => f,
                    Err(e) => {
                        println!("  slip family {dir:?}: {e}");
                        continue;
                    }
                };
                println!(
                    "  slip family {dir:?}: {} orbits, {:.2?}, stop {:?}",
                    f.orbits.len(),
                    t0.elapsed(),
                    f.stop
                );
                for (k, o) in f.orbits.iter().enumerate() {
                    if k % 10 == 0 || k + 1 == f.orbits.len() {
                        println!("    {}", line(o));
                    }
                }
                bifurcations(&f.bifurcations, "    ");
            }
        }
    }
}
