use nanoswim::model::*;
use nanoswim::simulate::*;
use std::time::Instant;
#[test]
fn explore() {
    let p = PhysicalParams::paper_nominal();
    for v in [ModelVariant::FirstPrinciples, ModelVariant::PaperPrinted] {
    for f in [1.0, 2.0, 4.0, 8.0, 12.0, 20.0, 40.0] {
        let t = Instant::now();
        let r = simulate(&p, f, v, &RunSettings::default()).unwrap();
        println!("{v:?} {f} Hz omega={:.4} {:?} vz={:.6} um/s slip={:.4} Hz delta={:.6} theta={:.6} beta={:?} settled={} spans {:.2e} {:.2e} {:.2e} maxsin {:.2e} t_end {:.1} wall={:?}",
            r.omega, r.regime, r.vz_um_s, r.slip_hz, r.delta, r.theta, r.beta, r.settled, r.evidence.beta_span, r.evidence.theta_span, r.evidence.delta_span, r.evidence.max_sin_theta, r.evidence.t_end, t.elapsed());
    }}
}
