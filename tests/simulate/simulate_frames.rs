//! The lab-frame 7-DOF integration (time-dependent field, full articulated
//! resistance) and the rotating-frame integration (reduced body balance) of
//! the same start agree; the quaternion chart passes through the planar states.

use nalgebra::Vector3;
use nanoswim::model::{ModelVariant, PhysicalParams, Swimmer};
use nanoswim::simulate::*;

fn compare(f_hz: f64) -> (f64, f64, f64) {
    let p = PhysicalParams::paper_nominal();
    let sw = Swimmer::new(p.to_params(f_hz).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let s = IntegratorSettings::default().with_tolerances(1e-12, 1e-14);
    let start = State::paper_start();
    let rot = integrate(&sw, Frame::Rotating, &start, 10.0, 0.05, &s).unwrap();
    let lab = integrate(&sw, Frame::Lab, &start, 10.0, 0.05, &s).unwrap();
    assert_eq!(rot.samples.len(), lab.samples.len());
    let (mut dpos, mut dang, mut drot) = (0.0f64, 0.0f64, 0.0f64);
    for (a, b) in rot.samples.iter().zip(lab.samples.iter()) {
        assert_eq!(a.t, b.t);
        dpos = dpos.max((a.position - b.position).norm());
        drot = drot.max((a.orientation - b.orientation).norm());
        dang = dang.max((a.delta - b.delta).abs());
        if !a.lab_euler.gimbal_locked && a.lab_euler.theta.sin() > 1e-3 {
            let d = |x: f64, y: f64| nanoswim::model::chart::wrap_pi(x - y).abs();
            dang = dang.max(d(a.lab_euler.first, b.lab_euler.first)).max(d(a.lab_euler.theta, b.lab_euler.theta)).max(d(a.lab_euler.psi, b.lab_euler.psi));
        }
    }
    println!("{f_hz} Hz: max |dr| = {dpos:.3e} l1, max |dR_1| = {drot:.3e}, max |d angle| = {dang:.3e}; stats rot {:?} lab {:?}", rot.stats, lab.stats);
    (dpos, drot, dang)
}

#[test]
fn lab_and_rotating_frames_agree() {
    for f in [4.0, 20.0, 40.0] {
        let (dp, dr, da) = compare(f);
        assert!(dp < 1e-6 && dr < 1e-6 && da < 1e-6, "{f} Hz: {dp} {dr} {da}");
    }
}

#[test]
fn planar_start_integrates_through_gimbal_lock() {
    // theta = pi exactly: the ZXZ chart is locked, the quaternion chart is not.
    let p = PhysicalParams::paper_nominal();
    let sw = Swimmer::new(p.to_params(1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let start = State::from_euler(0.0, Vector3::zeros(), 0.0, std::f64::consts::PI, 0.0, 2.0);
    let s = IntegratorSettings::default();
    let rot = integrate(&sw, Frame::Rotating, &start, 20.0, 0.5, &s).unwrap();
    let lab = integrate(&sw, Frame::Lab, &start, 20.0, 0.5, &s).unwrap();
    let max_sin = rot.samples.iter().map(|s| s.rotating_euler.theta.sin().abs()).fold(0.0, f64::max);
    let max_z = rot.samples.iter().map(|s| s.position[2].abs()).fold(0.0, f64::max);
    let d = (rot.last().unwrap().position - lab.last().unwrap().position).norm();
    println!("planar start: max |sin theta| = {max_sin:.2e}, max |z| = {max_z:.2e}, lab-rot end distance {d:.2e}");
    assert!(rot.samples.iter().all(|s| s.rotating_euler.gimbal_locked));
    assert!(max_sin < 1e-6 && max_z < 1e-12 && d < 1e-6);
}
