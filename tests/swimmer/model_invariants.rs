//! Structural properties the first-principles model must have: the reduced
//! system is the Schur complement of the full one, the two charts describe the
//! same dynamics, and the symmetries of the physics hold.

use crate::common;
use common::Rng;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector4};
use num_dual::Dual64;
use nanoswim::model::chart::{euler_zxz, rot_z};
use nanoswim::model::{euler_to_regular, ExpChart, LinkDrag, DragCoefficients, ModelVariant, Params, Swimmer};

fn general_params(rng: &mut Rng) -> Params {
    let link = |rng: &mut Rng| LinkDrag { c_t: rng.uniform(0.3, 2.0), c_n: rng.uniform(0.5, 3.0), d_t: rng.uniform(0.0, 0.05), d_n: rng.uniform(0.05, 0.5) };
    let mut drag = DragCoefficients { head: link(rng), tail: link(rng) };
    drag.head.c_t = 1.0;
    Params { alpha: rng.uniform(0.05, 5.0), omega: rng.uniform(0.1, 20.0), eta: rng.uniform(0.3, 3.0), h: rng.uniform(-1.0, 1.0), drag }
}

fn random_qa(rng: &mut Rng) -> Vector4<f64> {
    Vector4::new(rng.uniform(-3.1, 3.1), rng.uniform(0.05, 3.09), rng.uniform(-3.1, 3.1), rng.uniform(0.05, 3.09))
}

/// A' = A_aa - A_ad A_dd^{-1} A_da of the full 7-DOF matrix, and
/// g = b_a - omega A' e_beta (phi' = beta' + omega), for general parameters.
#[test]
fn reduced_system_is_schur_complement_of_full() {
    let mut rng = Rng::new(21);
    for _ in 0..200 {
        let p = general_params(&mut rng);
        let sw = Swimmer::first_principles(p).unwrap();
        let qa = random_qa(&mut rng);
        let mut q = SVector::<f64, 7>::zeros();
        q[0] = rng.uniform(-5.0, 5.0);
        q[1] = rng.uniform(-5.0, 5.0);
        q[2] = rng.uniform(-5.0, 5.0);
        q[3] = qa[0];
        q[4] = qa[1];
        q[5] = qa[2];
        q[6] = qa[3];
        let a = sw.full_matrix(&q);
        let add: SMatrix<f64, 7, 3> = a.fixed_view::<7, 3>(0, 0).into_owned();
        // rows: force (0..3), torques+joint (3..7); columns: positions (0..3), angles (3..7)
        let a_dd: Matrix3<f64> = add.fixed_view::<3, 3>(0, 0).into_owned();
        let a_ad: SMatrix<f64, 4, 3> = add.fixed_view::<4, 3>(3, 0).into_owned();
        let a_da: SMatrix<f64, 3, 4> = a.fixed_view::<3, 4>(0, 3).into_owned();
        let a_aa: SMatrix<f64, 4, 4> = a.fixed_view::<4, 4>(3, 3).into_owned();
        let schur = a_aa - a_ad * a_dd.lu().solve(&a_da).unwrap();
        let ap = sw.euler_a_prime(&qa).unwrap();
        assert!((schur - ap).abs().max() < 1e-11 * ap.abs().max().max(1.0));
        let b = sw.full_rhs(&q, 0.0);
        let ba = Vector4::new(b[3], b[4], b[5], b[6]);
        let g = ba - ap * Vector4::new(p.omega, 0.0, 0.0, 0.0);
        assert!((g - sw.euler_g(&qa).unwrap()).abs().max() < 1e-11);
    }
}

/// The full model's angular rates equal the reduced field plus the frame
/// rotation, and its translational velocity is the reduced head velocity.
#[test]
fn full_rates_agree_with_reduced_field() {
    let mut rng = Rng::new(22);
    for _ in 0..100 {
        let p = general_params(&mut rng);
        let sw = Swimmer::first_principles(p).unwrap();
        let qa = random_qa(&mut rng);
        let t = rng.uniform(0.0, 3.0);
        let phi = qa[0] + p.omega * t;
        let q = SVector::<f64, 7>::from_column_slice(&[1.0, -2.0, 0.5, phi, qa[1], qa[2], qa[3]]);
        let qd = sw.full_rates(&q, t).unwrap();
        let f = sw.euler_field(&qa).unwrap();
        assert!((qd[3] - p.omega - f[0]).abs() < 1e-10);
        for i in 1..4 {
            assert!((qd[3 + i] - f[i]).abs() < 1e-10);
        }
        let v_rot = sw.euler_head_velocity(&qa).unwrap();
        let v_lab = rot_z(p.omega * t) * v_rot;
        for i in 0..3 {
            assert!((qd[i] - v_lab[i]).abs() < 1e-10);
        }
    }
}

/// The orientation rate Q' is the same computed from the Euler field and from
/// the regular-chart field (exact derivatives along the flow by dual numbers).
#[test]
fn regular_and_euler_fields_agree() {
    let mut rng = Rng::new(23);
    for k in 0..200 {
        let p = general_params(&mut rng);
        let sw = Swimmer::first_principles(p).unwrap();
        let qa = random_qa(&mut rng);
        let chart = if k % 2 == 0 { ExpChart::planar() } else { ExpChart::new(euler_zxz(qa[0] + 0.3, qa[1] - 0.2, qa[2] + 0.4)) };
        let x = euler_to_regular(&chart, &qa);
        if Vector3::new(x[0], x[1], x[2]).norm() > 2.8 {
            continue;
        }
        let fe = sw.euler_field(&qa).unwrap();
        let fr = sw.regular_field(&chart, &x).unwrap();
        assert!((fe[3] - fr[3]).abs() < 1e-10);
        let qe = euler_zxz(
            Dual64::new(qa[0], fe[0]),
            Dual64::new(qa[1], fe[1]),
            Dual64::new(qa[2], fe[2]),
        );
        let u = Vector3::new(Dual64::new(x[0], fr[0]), Dual64::new(x[1], fr[1]), Dual64::new(x[2], fr[2]));
        let qr = chart.rotation(&u);
        for i in 0..9 {
            assert!((qe[i].re - qr[i].re).abs() < 1e-10);
            assert!((qe[i].eps - qr[i].eps).abs() < 1e-9, "{} vs {}", qe[i].eps, qr[i].eps);
        }
    }
}

/// Finite and smooth through theta = pi: the regular field and its Jacobian
/// along a path that crosses the gimbal lock, where the Euler chart refuses.
#[test]
fn regular_field_is_smooth_through_gimbal_lock() {
    let sw = Swimmer::first_principles(Params::paper_simplified(0.4, 3.0).unwrap()).unwrap();
    let chart = ExpChart::planar();
    let jac = |x: Vector4<f64>| {
        let (f, j) = num_dual::jacobian(|v| sw.regular_field(&chart, &v).unwrap(), &x);
        (f, j)
    };
    let mut prev: Option<(Vector4<f64>, SMatrix<f64, 4, 4>)> = None;
    for i in -20..=20 {
        let s = i as f64 * 1e-3; // u_1 = s tilts theta through pi
        let x = Vector4::new(s, 0.01, 0.3, 1.2);
        let (f, j) = jac(x);
        assert!(f.iter().chain(j.iter()).all(|v| v.is_finite()));
        if let Some((pf, pj)) = prev {
            assert!((f - pf).norm() < 1e-2 && (j - pj).norm() < 1e-1);
        }
        prev = Some((f, j));
    }
    // exactly on the lock the Euler field is singular and says so
    assert!(sw.euler_field(&Vector4::new(0.2, std::f64::consts::PI, 0.1, 1.0)).is_err());
    assert!(sw.regular_field(&chart, &Vector4::new(0.0, 0.0, 0.4, 1.0)).is_ok());
}

/// Translation and time invariance of the motion, on lab trajectories of the
/// full 7-DOF model: a swimmer started at a shifted position follows the
/// shifted trajectory, and one started a time `tau` later with its heading
/// turned by `omega tau` follows the original trajectory turned by
/// `R_z(omega tau)` about the field axis and delayed by `tau`.
#[test]
fn translation_and_time_invariance() {
    use nanoswim::simulate::{integrate, Frame, IntegratorSettings, State};
    let mut rng = Rng::new(24);
    let settings = IntegratorSettings::default();
    for _ in 0..6 {
        let p = general_params(&mut rng);
        let sw = Swimmer::first_principles(p).unwrap();
        let qa = random_qa(&mut rng);
        let span = 4.0 * std::f64::consts::PI / p.omega.abs();
        let dt = span / 16.0;
        let base = State::from_euler(0.0, Vector3::zeros(), qa[0], qa[1], qa[2], qa[3]);
        let t0 = integrate(&sw, Frame::Lab, &base, span, dt, &settings).unwrap();
        let scale = t0.samples.iter().map(|s| s.position.norm()).fold(1.0, f64::max);
        // translation
        let shift = Vector3::new(rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0));
        let shifted = State { position: shift, ..base };
        let t1 = integrate(&sw, Frame::Lab, &shifted, span, dt, &settings).unwrap();
        assert_eq!(t0.samples.len(), t1.samples.len());
        for (a, b) in t0.samples.iter().zip(&t1.samples) {
            assert!((b.position - shift - a.position).norm() < 1e-7 * (scale + shift.norm()), "translated path");
            assert!((b.orientation - a.orientation).amax() < 1e-7 && (b.delta - a.delta).abs() < 1e-7);
        }
        // time: start at tau with phi advanced by omega tau
        let tau = rng.uniform(0.1, 3.0);
        let turn = rot_z(p.omega * tau);
        let later = State { t: tau, position: Vector3::zeros(), orientation: turn * base.orientation, delta: base.delta };
        let t2 = integrate(&sw, Frame::Lab, &later, tau + span, dt, &settings).unwrap();
        for (a, b) in t0.samples.iter().zip(&t2.samples) {
            assert!((b.t - tau - a.t).abs() < 1e-12 * (1.0 + b.t));
            assert!((b.position - turn * a.position).norm() < 1e-7 * scale, "delayed path");
            assert!((b.orientation - turn * a.orientation).amax() < 1e-7 && (b.delta - a.delta).abs() < 1e-7);
        }
    }
}

/// Mirror symmetry z -> -z at h = 0: S = diag(1,1,-1), the mirrored swimmer
/// has Q -> S Q S and the same delta; its relative angular velocity is
/// (-w_x, -w_y, w_z) and its velocity S v (V_z reversed).
#[test]
fn mirror_symmetry_at_h_zero() {
    let s = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    let mut rng = Rng::new(25);
    for _ in 0..100 {
        let mut p = general_params(&mut rng);
        p.h = 0.0;
        for v in ModelVariant::ALL {
            let sw = Swimmer::new(p, v).unwrap();
            let qa = random_qa(&mut rng);
            let q = euler_zxz(qa[0], qa[1], qa[2]);
            let r = sw.body_rates(&q, qa[3]).unwrap();
            let m = sw.body_rates(&(s * q * s), qa[3]).unwrap();
            assert!((m.w_rel - Vector3::new(-r.w_rel[0], -r.w_rel[1], r.w_rel[2])).norm() < 1e-11);
            assert!((m.delta_dot - r.delta_dot).abs() < 1e-11);
            let v0 = q * r.v_body;
            let v1 = s * q * s * m.v_body;
            assert!((v1 - s * v0).norm() < 1e-11);
            // in Euler angles the mirror twin is (beta + pi, theta, psi - pi)
            let qm = euler_zxz(qa[0] + std::f64::consts::PI, qa[1], qa[2] - std::f64::consts::PI);
            assert!((qm - s * q * s).norm() < 1e-12);
        }
    }
}

/// Reversing the field sense (omega -> -omega) is the reflection y -> -y:
/// P = diag(1,-1,1), Q -> P Q D with D = diag(1,1,-1); rates map to
/// (-w_x, -w_y, w_z), delta' unchanged, velocity -> P v. Holds for any h.
#[test]
fn field_reversal_is_a_reflection() {
    let pm = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    let d = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    let mut rng = Rng::new(26);
    for _ in 0..100 {
        let p = general_params(&mut rng);
        let sw = Swimmer::first_principles(p).unwrap();
        let rev = sw.with_omega(-p.omega).unwrap();
        let qa = random_qa(&mut rng);
        let q = euler_zxz(qa[0], qa[1], qa[2]);
        let r = sw.body_rates(&q, qa[3]).unwrap();
        let m = rev.body_rates(&(pm * q * d), qa[3]).unwrap();
        assert!((m.w_rel - Vector3::new(-r.w_rel[0], -r.w_rel[1], r.w_rel[2])).norm() < 1e-11);
        assert!((m.delta_dot - r.delta_dot).abs() < 1e-11);
        assert!(((pm * q * d) * m.v_body - pm * (q * r.v_body)).norm() < 1e-11);
        // and the lab field is mirrored
        let t = 0.7;
        assert!((rev.field(t) - pm * sw.field(t)).norm() < 1e-15);
    }
}

/// The reduced resistance has the parity block structure of a planar body
/// ({x', y'} decoupled from {z', delta}) and is symmetric positive definite
/// away from aligned links.
#[test]
fn reduced_resistance_structure() {
    let mut rng = Rng::new(27);
    for _ in 0..100 {
        let p = general_params(&mut rng);
        let sw = Swimmer::first_principles(p).unwrap();
        let rr = sw.resistance(rng.uniform(0.1, 3.0)).unwrap();
        let r = rr.rotational;
        for (i, j) in [(0, 2), (0, 3), (1, 2), (1, 3)] {
            assert!(r[(i, j)].abs() < 1e-14 && r[(j, i)].abs() < 1e-14);
        }
        assert!((r - r.transpose()).abs().max() < 1e-13);
        assert!(r.symmetric_eigenvalues().iter().all(|&l| l > 0.0));
    }
}

#[test]
fn bad_state_is_a_typed_error() {
    let sw = Swimmer::first_principles(Params::paper_simplified(1.0, 1.0).unwrap()).unwrap();
    let bad = Vector4::new(f64::NAN, 1.0, 1.0, 1.0);
    assert!(matches!(sw.euler_field(&bad), Err(nanoswim::model::ModelError::NonFiniteState { name: "beta", .. })));
    assert!(sw.regular_field(&ExpChart::planar(), &Vector4::new(0.0, f64::INFINITY, 0.0, 1.0)).is_err());
    // aligned links with d_t = 0: R' is singular, reported as such
    assert!(matches!(
        sw.euler_field(&Vector4::new(0.1, 1.0, 0.2, 0.0)),
        Err(nanoswim::model::ModelError::Singular { .. })
    ));
}
