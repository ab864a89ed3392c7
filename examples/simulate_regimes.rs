//! Time integration at the paper's nominal parameters: the regime (tumbling,
//! helical, asynchronous), the mean swimming speed and the phase slip.
//! Run: `cargo run --release --example simulate_regimes`
use nanoswim::prelude::{simulate, ModelVariant, PhysicalParams, RunSettings};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let phys = PhysicalParams::paper_nominal();
    let settings = RunSettings::default();
    println!("{:>6}  {:<13} {:>12} {:>10} {:>8}", "f (Hz)", "regime", "V_z (um/s)", "slip (Hz)", "settled");
    for f_hz in [1.0, 4.0, 20.0] {
        let r = simulate(&phys, f_hz, ModelVariant::FirstPrinciples, &settings)?;
        println!("{:>6.1}  {:<13} {:>12.4} {:>10.4} {:>8}", r.f_hz, r.regime.name(), r.vz_um_s, r.slip_hz, r.settled);
    }
    Ok(())
}
