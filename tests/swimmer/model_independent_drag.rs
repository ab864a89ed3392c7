//! The model's resistance, `A(q)`, `b(q, t)`, rates, reduced field and
//! equilibria against an independent derivation: local resistive-force
//! theory integrated along each link's centreline by Gauss–Legendre
//! quadrature, in the lab frame, with the joint kinematics written from
//! scratch (no code of the crate is used to build the reference).
//!
//! Each link carries per-length drag densities: translational `ĉ_t` (along
//! its axis) and `ĉ_n` (normal), and rotational densities `d̂_t` (spin about
//! the axis) and `d̂_n` (about a normal). Integrated over a link of length `l`
//! these give the link-level coefficients the model takes:
//! `c_t = ĉ_t l`, `c_n = ĉ_n l`, `d_t = d̂_t l`, `d_n = ĉ_n l³/12 + d̂_n l`.
//! Balance: hydrodynamic force + 0 = 0, torque about the head centre +
//! magnetic torque `m × B` = 0 (`m` along the head axis), tail moment about
//! the joint axis − `alpha delta` = 0.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector4};
use nanoswim::branches::{equilibrium_vz, helical_at};
use nanoswim::model::resistance::{articulated_resistance, articulated_resistance_of, LinkDragOf};
use nanoswim::model::{DragCoefficients, LinkDrag, ModelVariant, Params, ReducedResistance, Swimmer};

/// Per-length drag densities of one link.
#[derive(Clone, Copy)]
struct Density {
    ct: f64,
    cn: f64,
    dt: f64,
    dn: f64,
}

impl Density {
    /// The link-level coefficients of a link of length `l`.
    fn link(&self, l: f64) -> LinkDrag {
        LinkDrag { c_t: self.ct * l, c_n: self.cn * l, d_t: self.dt * l, d_n: self.cn * l.powi(3) / 12.0 + self.dn * l }
    }
}

/// A swimmer described by densities (head length 1, tail length eta).
#[derive(Clone, Copy)]
struct Body {
    head: Density,
    tail: Density,
    eta: f64,
    alpha: f64,
    omega: f64,
    h: f64,
}

impl Body {
    fn params(&self) -> Params {
        let drag = DragCoefficients { head: self.head.link(1.0), tail: self.tail.link(self.eta) };
        Params { alpha: self.alpha, omega: self.omega, eta: self.eta, h: self.h, drag }.validated().unwrap()
    }
    fn swimmer(&self) -> Swimmer {
        Swimmer::new(self.params(), ModelVariant::FirstPrinciples).unwrap()
    }
}

fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}
fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// 5-point Gauss–Legendre nodes and weights on [-1, 1] (exact to degree 9;
/// the integrands below are polynomials of degree <= 3 along a link).
const GL: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// Lab-frame hydrodynamic force, torque about the head centre and tail moment
/// about the joint axis, for the configuration `q = (x, y, z, phi, theta, psi,
/// delta)` moving with rates `qd`.
fn hydro(b: &Body, q: &SVector<f64, 7>, qd: &SVector<f64, 7>) -> (Vector3<f64>, Vector3<f64>, f64) {
    let (phi, theta, psi, delta) = (q[3], q[4], q[5], q[6]);
    let r1 = rz(phi) * rx(theta) * rz(psi);
    let ez = Vector3::z();
    // ZXZ: w = phi' e_z + theta' (Rz(phi) e_x) + psi' (Rz(phi) Rx(theta) e_z)
    let w1 = ez * qd[3] + rz(phi) * Vector3::x() * qd[4] + rz(phi) * rx(theta) * ez * qd[5];
    let v = Vector3::new(qd[0], qd[1], qd[2]);
    hydro_of_motion(b, &r1, delta, &v, &w1, qd[6])
}

/// The same quadrature for a body whose head frame is `r1` (head axis
/// `r1 e_x`, joint axis `r1 e_z`), with head-centre velocity `v`, head angular
/// velocity `w1` and joint rate `joint_rate`, all in lab components.
fn hydro_of_motion(b: &Body, r1: &Matrix3<f64>, delta: f64, v: &Vector3<f64>, w1: &Vector3<f64>, joint_rate: f64) -> (Vector3<f64>, Vector3<f64>, f64) {
    let t1 = r1 * Vector3::x();
    let t2 = r1 * Vector3::new(delta.cos(), delta.sin(), 0.0);
    let joint_axis = r1 * Vector3::z();
    let w2 = w1 + joint_axis * joint_rate;
    let drag = |d: &Density, t: &Vector3<f64>, u: &Vector3<f64>| -> Vector3<f64> {
        let ut = t * t.dot(u);
        -(ut * d.ct + (u - ut) * d.cn)
    };
    let spin = |d: &Density, t: &Vector3<f64>, w: &Vector3<f64>| -> Vector3<f64> {
        let wt = t * t.dot(w);
        -(wt * d.dt + (w - wt) * d.dn)
    };
    let (mut force, mut torque, mut joint) = (Vector3::zeros(), Vector3::zeros(), 0.0);
    for &(xi, wq) in &GL {
        // head: s in [-1/2, 1/2], r - X = s t1
        let s = 0.5 * xi;
        let ws = 0.5 * wq;
        let arm = t1 * s;
        let f = drag(&b.head, &t1, &(v + w1.cross(&arm))) * ws;
        force += f;
        torque += arm.cross(&f) + spin(&b.head, &t1, w1) * ws;
        // tail: sigma in [0, eta], r - X = t1/2 + sigma t2
        let sigma = 0.5 * b.eta * (xi + 1.0);
        let wsig = 0.5 * b.eta * wq;
        let from_joint = t2 * sigma;
        let arm = t1 * 0.5 + from_joint;
        let u = v + w1.cross(&(t1 * 0.5)) + w2.cross(&from_joint);
        let f = drag(&b.tail, &t2, &u) * wsig;
        let tau = spin(&b.tail, &t2, &w2) * wsig;
        force += f;
        torque += arm.cross(&f) + tau;
        joint += joint_axis.dot(&(from_joint.cross(&f) + tau));
    }
    (force, torque, joint)
}

/// The body-frame generalised resistance `R(delta)` by quadrature: column
/// `j` is minus the (force, torque about the head centre, joint moment) for
/// the unit generalised velocity `xi = e_j`, `xi = (v, w, delta')`.
fn quadrature_resistance(b: &Body, delta: f64) -> SMatrix<f64, 7, 7> {
    let mut r = SMatrix::<f64, 7, 7>::zeros();
    for j in 0..7 {
        let xi = SVector::<f64, 7>::from_fn(|i, _| if i == j { 1.0 } else { 0.0 });
        let v = Vector3::new(xi[0], xi[1], xi[2]);
        let w = Vector3::new(xi[3], xi[4], xi[5]);
        let (f, tq, m) = hydro_of_motion(b, &Matrix3::identity(), delta, &v, &w, xi[6]);
        r.fixed_view_mut::<3, 1>(0, j).copy_from(&(-f));
        r.fixed_view_mut::<3, 1>(3, j).copy_from(&(-tq));
        r[(6, j)] = -m;
    }
    r
}

/// Lab rates `q'` from the independent balance at time `t`.
fn rates(b: &Body, q: &SVector<f64, 7>, t: f64) -> SVector<f64, 7> {
    rates_and_condition(b, q, t).0
}

/// The rates and the 2-norm condition number of the balance (a nearly
/// straight body with little axial spin drag, or a small `sin(theta)`, makes
/// the rates ill-conditioned: the comparison tolerance scales with it).
fn rates_and_condition(b: &Body, q: &SVector<f64, 7>, t: f64) -> (SVector<f64, 7>, f64) {
    let r1 = rz(q[3]) * rx(q[4]) * rz(q[5]);
    let field = Vector3::new((b.omega * t).cos(), (b.omega * t).sin(), b.h);
    let magnetic = (r1 * Vector3::x()).cross(&field);
    let mut h = SMatrix::<f64, 7, 7>::zeros();
    for j in 0..7 {
        let (f, tq, m) = hydro(b, q, &SVector::<f64, 7>::from_fn(|i, _| if i == j { 1.0 } else { 0.0 }));
        h.fixed_view_mut::<3, 1>(0, j).copy_from(&f);
        h.fixed_view_mut::<3, 1>(3, j).copy_from(&tq);
        h[(6, j)] = m;
    }
    let mut rhs = SVector::<f64, 7>::zeros();
    rhs.fixed_view_mut::<3, 1>(3, 0).copy_from(&(-magnetic));
    rhs[6] = b.alpha * q[6];
    let sv = h.singular_values();
    let cond = sv.max() / sv.min();
    (h.lu().solve(&rhs).unwrap(), cond)
}

/// A deterministic pseudo-random sequence in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn bodies() -> Vec<Body> {
    let slender = Density { ct: 1.0, cn: 2.0, dt: 0.0, dn: 0.0 };
    let mut out = Vec::new();
    for eta in [0.3, 0.5, 2.0, 5.0] {
        out.push(Body { head: slender, tail: slender, eta, alpha: 0.7, omega: 1.3, h: 0.0 });
    }
    // c_n / c_t != 2, d_t > 0, local normal rotational drag, different links, axial field
    let head = Density { ct: 1.0, cn: 1.6, dt: 0.05, dn: 0.02 };
    let tail = Density { ct: 0.8, cn: 1.9, dt: 0.03, dn: 0.01 };
    for eta in [0.3, 0.5, 2.0, 5.0] {
        out.push(Body { head, tail, eta, alpha: 1.7, omega: 2.1, h: 0.3 });
    }
    out
}

fn random_state(g: &mut Lcg) -> SVector<f64, 7> {
    SVector::<f64, 7>::from_column_slice(&[
        g.range(-2.0, 2.0),
        g.range(-2.0, 2.0),
        g.range(-2.0, 2.0),
        g.range(-3.0, 3.0),
        g.range(0.3, 2.8),
        g.range(-3.0, 3.0),
        g.range(-2.5, 2.5),
    ])
}

fn rel(a: f64, scale: f64) -> f64 {
    a / scale.max(f64::MIN_POSITIVE)
}

#[test]
fn slender_coefficients_are_the_line_integrals_of_uniform_densities() {
    // The paper's drag: drag proportional to length, c_n = 2 c_t, d_t = 0, d_n = c_n l^2/12.
    let slender = Density { ct: 1.0, cn: 2.0, dt: 0.0, dn: 0.0 };
    for eta in [0.3, 0.5, 1.0, 2.0, 5.0] {
        let d = DragCoefficients::slender(eta);
        for (got, want) in [(d.head, slender.link(1.0)), (d.tail, slender.link(eta))] {
            for (g, w) in [(got.c_t, want.c_t), (got.c_n, want.c_n), (got.d_t, want.d_t), (got.d_n, want.d_n)] {
                assert!((g - w).abs() <= 1e-15 * w.abs().max(1.0), "eta {eta}: {g} vs {w}");
            }
        }
    }
}

#[test]
fn full_matrix_and_rhs_match_resistive_force_quadrature() {
    let mut g = Lcg(7);
    for b in bodies() {
        let sw = b.swimmer();
        for _ in 0..20 {
            let q = random_state(&mut g);
            let qd = SVector::<f64, 7>::from_fn(|_, _| g.range(-1.0, 1.0));
            let t = g.range(0.0, 5.0);
            // A(q) q' = -(hydrodynamic force, torque, joint moment) in body components
            let r1 = rz(q[3]) * rx(q[4]) * rz(q[5]);
            let (f, tq, m) = hydro(&b, &q, &qd);
            let mut want = SVector::<f64, 7>::zeros();
            want.fixed_view_mut::<3, 1>(0, 0).copy_from(&(-(r1.transpose() * f)));
            want.fixed_view_mut::<3, 1>(3, 0).copy_from(&(-(r1.transpose() * tq)));
            want[6] = -m;
            let got = sw.full_matrix(&q) * qd;
            let err = (got - want).amax();
            assert!(rel(err, want.amax()) < 1e-13, "eta {} A q': {err:e}", b.eta);
            // b(q, t) = (0, m x B in body components, -alpha delta)
            let field = Vector3::new((b.omega * t).cos(), (b.omega * t).sin(), b.h);
            let mag = r1.transpose() * (r1 * Vector3::x()).cross(&field);
            let rhs = sw.full_rhs(&q, t);
            let want_b = SVector::<f64, 7>::from_column_slice(&[0.0, 0.0, 0.0, mag[0], mag[1], mag[2], -b.alpha * q[6]]);
            assert!(rel((rhs - want_b).amax(), want_b.amax()) < 1e-14, "eta {} b", b.eta);
            // rates
            let got = sw.full_rates(&q, t).unwrap();
            let (want, cond) = rates_and_condition(&b, &q, t);
            let tol = 1e-14 * cond;
            assert!(rel((got - want).amax(), want.amax()) < tol, "eta {} rates: {got} vs {want}", b.eta);
        }
    }
}

#[test]
fn reduced_field_is_the_rotating_frame_view_of_the_lab_rates() {
    // At t = 0 the field is (1, 0, h), so beta = phi and beta' = phi' - omega.
    let mut g = Lcg(11);
    for b in bodies() {
        let sw = b.swimmer();
        for _ in 0..20 {
            let mut q = random_state(&mut g);
            q[0] = 0.0;
            q[1] = 0.0;
            q[2] = 0.0;
            let qa = Vector4::new(q[3], q[4], q[5], q[6]);
            let got = sw.euler_field(&qa).unwrap();
            let (lab, cond) = rates_and_condition(&b, &q, 0.0);
            let want = Vector4::new(lab[3] - b.omega, lab[4], lab[5], lab[6]);
            let tol = 1e-14 * cond;
            assert!(rel((got - want).amax(), want.amax()) < tol, "eta {}: {got} vs {want}", b.eta);
            // lab velocity of the head centre, rotating-frame components at t = 0
            let v = sw.euler_head_velocity(&qa).unwrap();
            let want_v = Vector3::new(lab[0], lab[1], lab[2]);
            assert!(rel((v - want_v).amax(), want_v.amax()) < tol, "eta {} velocity", b.eta);
        }
    }
}

#[test]
fn equilibria_are_fixed_points_of_the_independent_balance() {
    // Closed-form helical equilibria (h = 0) of slender and general drag:
    // in the lab, phi' = omega and theta' = psi' = delta' = 0, and the axial
    // speed is the model's V_z.
    let mut checked = 0;
    for mut b in bodies() {
        b.h = 0.0;
        for omega in [0.8, 1.5, 3.0, 6.0] {
            b.omega = omega;
            let sw = b.swimmer();
            let Ok(points) = helical_at(&sw, omega) else { continue };
            for (_, p) in points {
                let qa = p.qa;
                let q = SVector::<f64, 7>::from_column_slice(&[0.0, 0.0, 0.0, qa[0], qa[1], qa[2], qa[3]]);
                let lab = rates(&b, &q, 0.0);
                let ang = Vector4::new(lab[3] - omega, lab[4], lab[5], lab[6]);
                assert!(ang.amax() < 1e-9 * omega, "eta {} omega {omega}: {ang}", b.eta);
                let vz = equilibrium_vz(&sw, &qa, omega).unwrap();
                assert!((vz - lab[2]).abs() <= 1e-9 * lab.fixed_rows::<3>(0).amax().max(1e-300), "V_z {vz} vs {}", lab[2]);
                checked += 1;
            }
        }
    }
    assert!(checked >= 20, "only {checked} equilibria checked");
}

/// A straight body (delta = 0) with its joint locked (delta' = 0, the joint
/// moment is a reaction): velocity `(v, w)` of the model's resistance `R(0)`
/// under a force and torque (about the head centre) `F`.
fn straight_response(drag: &DragCoefficients, eta: f64, force: SVector<f64, 6>) -> SVector<f64, 6> {
    let r = articulated_resistance(drag, eta, 0.0f64);
    r.fixed_view::<6, 6>(0, 0).into_owned().lu().solve(&force).unwrap()
}

#[test]
fn straight_rod_textbook_resistances() {
    let head = Density { ct: 1.0, cn: 2.0, dt: 0.04, dn: 0.0 };
    let tail = head;
    for eta in [0.3, 1.0, 2.0, 5.0] {
        let drag = DragCoefficients { head: head.link(1.0), tail: tail.link(eta) };
        let length = 1.0 + eta;
        // spin about its own axis: rate = torque / (d_t,1 + d_t,2)
        let mut f = SVector::<f64, 6>::zeros();
        f[3] = 0.3;
        let xi = straight_response(&drag, eta, f);
        let want = 0.3 / (head.dt * 1.0 + tail.dt * eta);
        assert!((xi[3] - want).abs() <= 1e-13 * want, "eta {eta}: spin {} vs {want}", xi[3]);
        assert!(xi.iter().enumerate().all(|(i, v)| i == 3 || v.abs() <= 1e-13 * want));
        // pull along the axis: speed = force / (c_t L)
        let mut f = SVector::<f64, 6>::zeros();
        f[0] = 0.7;
        let xi = straight_response(&drag, eta, f);
        assert!((xi[0] - 0.7 / (head.ct * length)).abs() < 1e-13, "eta {eta}: axial pull");
        // pure torque about a normal: a uniform free rod turns about its
        // midpoint with rate = torque / (c_n L^3 / 12); the head centre
        // (at distance L/2 - 1/2 behind the midpoint) moves at w x r.
        let mut f = SVector::<f64, 6>::zeros();
        f[5] = 0.9;
        let xi = straight_response(&drag, eta, f);
        let w = 0.9 / (head.cn * length.powi(3) / 12.0);
        assert!((xi[5] - w).abs() <= 1e-12 * w, "eta {eta}: broadside {} vs {w}", xi[5]);
        // midpoint at x' = L/2 - 1/2; v_head = w e_z x (-(L/2 - 1/2) e_x) = -w (L/2 - 1/2) e_y
        let want_vy = -w * (0.5 * length - 0.5);
        assert!((xi[1] - want_vy).abs() <= 1e-12 * w, "eta {eta}: head velocity {} vs {want_vy}", xi[1]);
    }
}

#[test]
fn locked_joint_is_the_one_body_rod() {
    // With the joint locked (delta' = 0, the spring takes the joint moment),
    // the straight swimmer is one rigid rod: its in-plane rotational
    // resistance about the torque-free point is c_n L^3/12, so its planar
    // tumbling lag obeys sin(lag) = omega c_n L^3 / 12 and the rigid rod steps
    // out at omega = 12 / (c_n L^3). The model's R'(0) must give exactly that.
    for eta in [0.3, 1.0, 2.0, 5.0] {
        let drag = DragCoefficients::slender(eta);
        let r = articulated_resistance(&drag, eta, 0.0f64);
        // eliminate v (force-free) with the joint locked: the 4x4 block
        // (v_x, v_y, v_z, w_z) of R, Schur complement onto w_z
        let idx = [0usize, 1, 2, 5];
        let m = SMatrix::<f64, 4, 4>::from_fn(|i, j| r[(idx[i], idx[j])]);
        let rvv = m.fixed_view::<3, 3>(0, 0).into_owned();
        let rvw = m.fixed_view::<3, 1>(0, 3).into_owned();
        let rwv = m.fixed_view::<1, 3>(3, 0).into_owned();
        let eff = m[(3, 3)] - (rwv * rvv.lu().solve(&rvw).unwrap())[(0, 0)];
        let want = 2.0 * (1.0 + eta).powi(3) / 12.0;
        assert!((eff - want).abs() <= 1e-13 * want, "eta {eta}: {eff} vs {want}");
        // the model's reduced (force-free) resistance R' has the same zz entry when delta' = 0
        let sw = Swimmer::new(Params::slender(1.0, 0.5, eta, 0.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        let rr = sw.resistance(0.0f64).unwrap();
        assert!((rr.rotational[(2, 2)] - want).abs() <= 1e-13 * want, "eta {eta}: R'_zz {}", rr.rotational[(2, 2)]);
    }
}

/// Joint angles of the resistance comparisons: straight (where several
/// couplings vanish by symmetry but their derivatives do not), bent both
/// ways, folded back.
const DELTAS: [f64; 6] = [0.0, 0.4, -1.1, 2.0, -2.9, 3.1];

#[test]
fn resistance_matrix_is_the_quadrature_of_local_drag() {
    for b in bodies() {
        let drag = b.params().drag;
        for delta in DELTAS {
            let want = quadrature_resistance(&b, delta);
            let got = articulated_resistance(&drag, b.eta, delta);
            let err = (got - want).amax();
            assert!(err <= 1e-13 * want.amax(), "eta {} delta {delta}: {err:e}", b.eta);
            // the same through the dual-scalar entry point with constant coefficients
            let of = articulated_resistance_of(&LinkDragOf::constant(&drag.head), &LinkDragOf::constant(&drag.tail), b.eta, delta);
            assert!((of - want).amax() <= 1e-13 * want.amax(), "eta {} delta {delta}: _of", b.eta);
        }
    }
    // LinkDragOf::slender (the eta-continuation's tail) is the line integral
    // of the uniform slender densities c_t = 1, c_n = 2, d_t = d_n = 0
    let slender = Density { ct: 1.0, cn: 2.0, dt: 0.0, dn: 0.0 };
    for eta in [0.3, 0.5, 1.0, 2.0, 5.0] {
        let got = LinkDragOf::<f64>::slender(eta, eta);
        let want = slender.link(eta);
        for (g, w) in [(got.c_t, want.c_t), (got.c_n, want.c_n), (got.d_t, want.d_t), (got.d_n, want.d_n)] {
            assert!((g - w).abs() <= 1e-15 * w.abs().max(1.0), "eta {eta}: {g} vs {w}");
        }
    }
}

/// The force-free reduction of a 7x7 resistance by nalgebra's LU:
/// `T = -R_vv^{-1} R_va`, `R' = R_aa + R_av T`.
fn schur(r: &SMatrix<f64, 7, 7>) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 3, 4>) {
    let rvv = r.fixed_view::<3, 3>(0, 0).into_owned();
    let t = -rvv.lu().solve(&r.fixed_view::<3, 4>(0, 3).into_owned()).unwrap();
    (r.fixed_view::<4, 4>(3, 3).into_owned() + r.fixed_view::<4, 3>(3, 0) * t, t)
}

#[test]
fn reduced_resistance_is_the_force_free_response_of_the_quadrature() {
    let mut g = Lcg(23);
    for b in bodies() {
        let drag = b.params().drag;
        for delta in DELTAS {
            let full = quadrature_resistance(&b, delta);
            let (rot, tr) = schur(&full);
            let parity = ReducedResistance::new(&drag, b.eta, delta).unwrap();
            let dense = ReducedResistance::from_full(&full).unwrap();
            let of = ReducedResistance::new_of(&LinkDragOf::constant(&drag.head), &LinkDragOf::constant(&drag.tail), b.eta, delta).unwrap();
            for (name, rr) in [("new", parity), ("from_full", dense), ("new_of", of)] {
                let e_rot = (rr.rotational - rot).amax() / rot.amax();
                let e_tr = (rr.translation - tr).amax() / tr.amax().max(1.0);
                assert!(e_rot <= 1e-13 && e_tr <= 1e-13, "{name} eta {} delta {delta}: {e_rot:e} {e_tr:e}", b.eta);
            }
            // direct: the head-centre velocity v = T (w, delta') makes the
            // quadrature's net force vanish, and the torque and joint moment
            // it leaves are -R' (w, delta')
            for _ in 0..4 {
                let xa = Vector4::new(g.range(-1.0, 1.0), g.range(-1.0, 1.0), g.range(-1.0, 1.0), g.range(-1.0, 1.0));
                let v = parity.translation * xa;
                let w = Vector3::new(xa[0], xa[1], xa[2]);
                let (f, tq, m) = hydro_of_motion(&b, &Matrix3::identity(), delta, &v, &w, xa[3]);
                let scale = full.amax() * (v.amax() + xa.amax());
                assert!(f.amax() <= 1e-13 * scale, "eta {} delta {delta}: net force {f}", b.eta);
                let want = -Vector4::new(tq[0], tq[1], tq[2], m);
                let got = parity.rotational * xa;
                assert!((got - want).amax() <= 1e-13 * scale, "eta {} delta {delta}: {got} vs {want}", b.eta);
            }
        }
    }
}

#[test]
fn reduced_resistance_derivative_in_delta_is_the_quadrature_difference() {
    // d R'/d delta and d T/d delta from dual numbers against a central
    // difference of the quadrature's force-free reduction (step 1e-5: the
    // truncation error is ~1e-10 of the scale). At delta = 0 the couplings
    // between the joint rate and v_x, and between w_z and v_x, vanish by
    // symmetry while their derivatives do not.
    let h = 1e-5;
    for b in bodies() {
        let drag = b.params().drag;
        for delta in DELTAS {
            let d = num_dual::Dual64::new(delta, 1.0);
            let rr = ReducedResistance::new(&drag, b.eta, d).unwrap();
            let (rp, tp) = schur(&quadrature_resistance(&b, delta + h));
            let (rm, tm) = schur(&quadrature_resistance(&b, delta - h));
            let want_rot = (rp - rm) / (2.0 * h);
            let want_tr = (tp - tm) / (2.0 * h);
            let scale = rp.amax().max(tp.amax());
            for i in 0..4 {
                for k in 0..4 {
                    let e = rr.rotational[(i, k)].eps - want_rot[(i, k)];
                    assert!(e.abs() <= 1e-7 * scale, "eta {} delta {delta} R'[{i},{k}]: {e:e}", b.eta);
                }
                for j in 0..3 {
                    let e = rr.translation[(j, i)].eps - want_tr[(j, i)];
                    assert!(e.abs() <= 1e-7 * scale, "eta {} delta {delta} T[{j},{i}]: {e:e}", b.eta);
                }
            }
        }
    }
}

#[test]
fn full_rates_jacobian_is_the_quadrature_difference_at_a_straight_body() {
    // A straight body (delta = 0) with phi = psi = 0 has many entries of A(q)
    // whose value vanishes while their derivatives do not: the dual-number
    // Jacobian of q' = A^{-1} b must still be the derivative, here against a
    // central difference (step 1e-5) of the independent balance's rates.
    // Bodies with d_t > 0 only: a straight slender body (d_t = 0) cannot
    // resist spin about its axis and A(q) is singular there.
    let h = 1e-5;
    let mut checked = 0;
    for b in bodies().into_iter().filter(|b| b.head.dt > 0.0) {
        let sw = b.swimmer();
        for (theta, t) in [(1.0, 0.0), (0.6, 0.7), (2.2, 1.9)] {
            let q = SVector::<f64, 7>::from_column_slice(&[0.0, 0.0, 0.0, 0.0, theta, 0.0, 0.0]);
            let (f, jac) = num_dual::jacobian(|y: SVector<num_dual::DualSVec64<7>, 7>| sw.full_rates(&y, num_dual::DualSVec64::<7>::from(t)).unwrap(), &q);
            let (want_f, cond) = rates_and_condition(&b, &q, t);
            let scale = want_f.amax();
            assert!((f - want_f).amax() <= 1e-14 * cond * scale, "eta {}: rates", b.eta);
            for j in 0..7 {
                let mut dq = SVector::<f64, 7>::zeros();
                dq[j] = h;
                let fd = (rates(&b, &(q + dq), t) - rates(&b, &(q - dq), t)) / (2.0 * h);
                let err = (jac.column(j) - fd).amax();
                assert!(err <= 1e-6 * cond * scale.max(fd.amax()), "eta {} theta {theta} column {j}: {err:e} ({})", b.eta, fd.amax());
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 4 * 3 * 7);
}
