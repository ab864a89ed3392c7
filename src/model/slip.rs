//! A chart of SO(3) for motions that wind about the field axis (slips).
//!
//! The head orientation relative to the rotating frame is written
//!
//! `Q = R_z(gamma) exp([v]_x) Q_0`,  `v = (a, b, 0)`,
//!
//! a *twist* `gamma` about the field's rotation axis `z` after a *swing*
//! `exp([v]_x)` about a horizontal axis, applied to a base orientation `Q_0`.
//! The twist is an angle: `gamma -> gamma + 2 pi` gives the same orientation,
//! so a motion in which the head slips `k` times behind the field is a
//! periodic orbit with `gamma(T) = gamma(0) - 2 pi k` (a *rotation* in AUTO's
//! terms), which the collocation engine continues without reducing angles.
//!
//! The chart is regular wherever the swing angle `|v|` is below `pi`, that is
//! everywhere except the one direction `Q Q_0^T e_z = -e_z`. With the default
//! base `Q_0 = R_x(pi)` (planar tumbling, `theta = pi`) that is `theta = 0`
//! only: planar motion with `theta = pi` sits at `v = 0`, in the middle of the
//! chart, where the ZXZ Euler chart is singular.
//!
//! Kinematics. With `Q' = Q [w]_x` (body angular velocity `w` relative to the
//! rotating frame) and `J_r` the right Jacobian of SO(3),
//!
//! `Q_0 w = gamma' exp(-[v]) e_z + J_r(v) (a', b', 0)`;
//!
//! multiplying by `J_r^{-1}(v)` and using `J_r^{-1}(v) exp(-[v]) = J_r^{-1}(-v)`,
//!
//! `y = J_r^{-1}(v) Q_0 w = gamma' z + (a', b', 0)`,  `z = J_r^{-1}(-v) e_z`,
//!
//! so `gamma' = y_3 / z_3`, `a' = y_1 - gamma' z_1`, `b' = y_2 - gamma' z_2`,
//! with `z_3 = (t/2) cot(t/2)`, `t = |v|`: positive for `t < pi`.

use super::chart::{hat, nearest_rotation, rot_x, rot_z, so3_exp, so3_exp_and_right_jacobian_inv, so3_exp_and_right_jacobian_inv_derivatives};
use super::error::ModelError;
use super::resistance::ReducedResistance;
use super::scalar::{c, DualScalar};
use super::swimmer::{check_finite, Swimmer};
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use std::f64::consts::PI;

/// Swing angles `|v|` at or beyond this are outside the chart (`z_3 <= 0.01`
/// there: the twist rate would be amplified a hundredfold).
pub const SLIP_CHART_LIMIT: f64 = 3.1;

/// The twist-swing chart `Q = R_z(gamma) exp([(a, b, 0)]_x) Q_0` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipChart {
    /// The base orientation `Q_0` (a rotation matrix).
    pub base: Matrix3<f64>,
}

impl SlipChart {
    /// Chart with base `base` (re-orthonormalised).
    pub fn new(base: Matrix3<f64>) -> Self {
        SlipChart { base: nearest_rotation(&base).into_inner() }
    }

    /// Base `R_x(pi)`: centred on planar motion with `theta = pi`, singular only at `theta = 0`.
    pub fn planar() -> Self {
        SlipChart { base: rot_x(PI) }
    }

    /// Base the identity: centred on `theta = 0`, singular only at `theta = pi`.
    pub fn upright() -> Self {
        SlipChart { base: Matrix3::identity() }
    }

    /// `Q(gamma, a, b) = R_z(gamma) exp([(a, b, 0)]_x) Q_0`.
    pub fn rotation<D: DualScalar>(&self, gamma: D, a: D, b: D) -> Matrix3<D> {
        rot_z(gamma) * so3_exp(&Vector3::new(a, b, D::zero())) * self.base.map(c::<D>)
    }

    /// Coordinates `(gamma, a, b)` of the orientation `q`, with `gamma` the
    /// representative nearest `gamma_ref` (so that a sampled motion can be
    /// unwrapped). `None` where the chart is singular or beyond
    /// [`SLIP_CHART_LIMIT`].
    ///
    /// With `M = q Q_0^T` and `m = M e_z`: the swing `S` is the rotation by
    /// `acos(m_z)` about `e_z x m` (taking `e_z` to `m`), the twist is
    /// `R_z(gamma) = S^T M`, and `exp([v]) = R_z(-gamma) S R_z(gamma)`.
    pub fn coordinates(&self, q: &Matrix3<f64>, gamma_ref: f64) -> Option<Vector3<f64>> {
        let m = nearest_rotation(&(q * self.base.transpose())).into_inner();
        let mz = m.column(2).into_owned();
        let angle = mz[2].clamp(-1.0, 1.0).acos();
        if angle >= SLIP_CHART_LIMIT {
            return None;
        }
        let axis = Vector3::z().cross(&mz);
        let s = if axis.norm() > 1e-300 { axis / axis.norm() * angle } else { Vector3::zeros() };
        let swing = so3_exp(&s);
        let twist = swing.transpose() * m;
        let g0 = twist[(1, 0)].atan2(twist[(0, 0)]);
        let gamma = g0 + 2.0 * PI * ((gamma_ref - g0) / (2.0 * PI)).round();
        let v = rot_z(-gamma) * s;
        Some(Vector3::new(gamma, v[0], v[1]))
    }

    /// A chart whose singular direction stays as far as possible from the
    /// orientations `qs`: the chart with base `Q_0` is singular where
    /// `Q b = -e_z`, `b = Q_0^T e_z`, so `b` is chosen among 26 directions
    /// (the cube's faces, edges and corners) to maximise its smallest angle
    /// to the body directions `-Q^T e_z`; `Q_0` turns `b` to `e_z` by the
    /// shortest rotation (`R_x(pi)` for `b = -e_z`: [`SlipChart::planar`]).
    /// Returns the chart and that smallest angle (rad).
    pub fn avoiding<'a>(qs: impl Iterator<Item = &'a Matrix3<f64>> + Clone) -> (Self, f64) {
        let mut best = (SlipChart::planar(), -1.0);
        for i in -1i32..=1 {
            for j in -1i32..=1 {
                for k in -1i32..=1 {
                    if i == 0 && j == 0 && k == 0 {
                        continue;
                    }
                    let b = Vector3::new(i as f64, j as f64, k as f64).normalize();
                    let worst = qs
                        .clone()
                        .map(|q| {
                            let d = -(q.transpose() * Vector3::z());
                            d.dot(&b).clamp(-1.0, 1.0).acos()
                        })
                        .fold(PI, f64::min);
                    if worst > best.1 + 1e-12 {
                        best = (SlipChart::turning(&b), worst);
                    }
                }
            }
        }
        best
    }

    /// The chart whose base turns the body direction `b` (unit) to `e_z`.
    fn turning(b: &Vector3<f64>) -> Self {
        let axis = b.cross(&Vector3::z());
        if axis.norm() < 1e-12 {
            return if b[2] > 0.0 { SlipChart::upright() } else { SlipChart::planar() };
        }
        let angle = b[2].clamp(-1.0, 1.0).acos();
        SlipChart { base: so3_exp(&(axis.normalize() * angle)) }
    }

    /// The swing angle `|v| = |(a, b)|` of a state (the distance to the
    /// chart's singular direction is `pi - |v|`).
    pub fn swing(x: &[f64]) -> f64 {
        x[1].hypot(x[2])
    }
}

impl Swimmer {
    /// `x' = f(x)` for `x = (gamma, a, b, delta)` in the [`SlipChart`] at the
    /// field frequency `omega` (units `1/t_m`): the body balance gives the
    /// relative angular velocity `w` and `delta'`; the chart's kinematics
    /// (module docs) give `(gamma', a', b')`.
    ///
    /// Errors: those of [`Swimmer::body_rates_at`], and
    /// [`ModelError::Singular`] at swing angles `|v| >= SLIP_CHART_LIMIT`.
    pub fn slip_field_at<D: DualScalar>(&self, chart: &SlipChart, x: &Vector4<D>, omega: D) -> Result<Vector4<D>, ModelError> {
        for v in x.iter() {
            check_finite("slip-chart state", v.re())?;
        }
        let rr = self.resistance(x[3])?;
        self.slip_field_with(chart, x, omega, &rr)
    }

    /// [`Swimmer::slip_field_at`] with a given reduced resistance `rr` at the
    /// state's `delta = x[3]` ([`Swimmer::body_rates_with`]).
    pub fn slip_field_with<D: DualScalar>(&self, chart: &SlipChart, x: &Vector4<D>, omega: D, rr: &ReducedResistance<D>) -> Result<Vector4<D>, ModelError> {
        for v in x.iter() {
            check_finite("slip-chart state", v.re())?;
        }
        let v = Vector3::new(x[1], x[2], D::zero());
        if x[1].re().hypot(x[2].re()) >= SLIP_CHART_LIMIT {
            return Err(ModelError::Singular { reason: "swing angle of the slip chart reached its limit (re-base the chart)" });
        }
        // exp([v]) and J_r^{-1}(v) share their coefficients, and
        // J_r^{-1}(-v) = J_r^{-1}(v) - [v]_x
        let (e, jinv) = so3_exp_and_right_jacobian_inv(&v);
        let base = chart.base.map(c::<D>);
        let q = rot_z(x[0]) * e * base;
        let r = self.body_rates_with(rr, &q, x[3], omega)?;
        let w0 = base * r.w_rel;
        let y = jinv * w0;
        let z = (jinv - hat(&v)).column(2).into_owned();
        let gd = y[2] / z[2];
        Ok(Vector4::new(gd, y[0] - gd * z[0], y[1] - gd * z[1], r.delta_dot))
    }

    /// `f = slip_field_at(chart, x, omega)` with its exact Jacobian `f_x`
    /// and `f_omega`, by the chain rule (all in `f64`, no dual sweeps of the
    /// kinematics):
    ///
    /// * `Q = R_z(gamma) exp([v]) Q_0`, `v = (a, b, 0)`: `dQ/d gamma = [e_z] Q`,
    ///   `dQ/d v_j = R_z(gamma) exp([v]) [J_r(v) e_j]_x Q_0` (closed forms of
    ///   [`super::chart`]);
    /// * the body balance and its derivatives along those three directions,
    ///   `delta` and `omega` (`R'`, `R_rot` from one `Dual64` pass in `delta`;
    ///   the same solve as [`Swimmer::regular_linearization`]);
    /// * the kinematics `y = J_r^{-1}(v) Q_0 w`, `z = J_r^{-1}(-v) e_z`,
    ///   `gamma' = y_3 / z_3`, `(a', b') = (y_1, y_2) - gamma' (z_1, z_2)`,
    ///   differentiated with `d J_r^{-1}(v) / d v_j` and
    ///   `d J_r^{-1}(-v) / d v_j = d J_r^{-1}(v) / d v_j - [e_j]_x`
    ///   (`J_r^{-1}(-v) = J_r^{-1}(v) - [v]_x`):
    ///   `d gamma' = (dy_3 - gamma' dz_3) / z_3`,
    ///   `d a' = dy_1 - d gamma' z_1 - gamma' dz_1` (and `b'` alike).
    ///
    /// The same derivatives as five `Dual64` sweeps of the field (up to
    /// rounding). Returns `(f, f_x, f_omega)`.
    ///
    /// Errors: those of [`Swimmer::slip_field_at`].
    #[allow(clippy::type_complexity)]
    pub fn slip_linearization(&self, chart: &SlipChart, x: &Vector4<f64>, omega: f64) -> Result<(Vector4<f64>, Matrix4<f64>, Vector4<f64>), ModelError> {
        for v in x.iter() {
            check_finite("slip-chart state", *v)?;
        }
        if x[1].hypot(x[2]) >= SLIP_CHART_LIMIT {
            return Err(ModelError::Singular { reason: "swing angle of the slip chart reached its limit (re-base the chart)" });
        }
        let v = Vector3::new(x[1], x[2], 0.0);
        let (e, jinv, de, djinv) = so3_exp_and_right_jacobian_inv_derivatives(&v);
        let rz = rot_z(x[0]);
        let q = rz * e * chart.base;
        let dq = [hat(&Vector3::<f64>::z()) * q, rz * de[0] * chart.base, rz * de[1] * chart.base];
        let dx = self.balance_linearization(&q, &dq, x[3], omega)?;
        let w0 = chart.base * dx[0].xyz();
        let y = jinv * w0;
        let z = (jinv - hat(&v)).column(2).into_owned();
        let gd = y[2] / z[2];
        let f = Vector4::new(gd, y[0] - gd * z[0], y[1] - gd * z[1], dx[0][3]);
        // column j of (f_x, f_omega): direction 0 gamma, 1 a, 2 b, 3 delta, 4 omega
        let column = |j: usize| {
            let d = &dx[1 + j];
            let mut dy = jinv * (chart.base * d.xyz());
            let mut dz = Vector3::zeros();
            if j == 1 || j == 2 {
                dy += djinv[j - 1] * w0;
                dz = (djinv[j - 1] - hat(&Vector3::ith(j - 1, 1.0))).column(2).into_owned();
            }
            let dgd = (dy[2] - gd * dz[2]) / z[2];
            Vector4::new(dgd, dy[0] - dgd * z[0] - gd * dz[0], dy[1] - dgd * z[1] - gd * dz[1], d[3])
        };
        let mut fx = Matrix4::zeros();
        for j in 0..4 {
            fx.set_column(j, &column(j));
        }
        Ok((f, fx, column(4)))
    }

    /// Head-centre velocity in rotating-frame components (`l_1/t_m`; its
    /// `z` component is the lab `V_z`) at a slip-chart state.
    pub fn slip_head_velocity<D: DualScalar>(&self, chart: &SlipChart, x: &Vector4<D>, omega: D) -> Result<Vector3<D>, ModelError> {
        let q = chart.rotation(x[0], x[1], x[2]);
        let r = self.body_rates_at(&q, x[3], omega)?;
        Ok(q * r.v_body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::chart::hat;
    use crate::model::{ModelVariant, Params};

    /// `coordinates` inverts `rotation`, with the twist unwrapped to the reference.
    #[test]
    fn coordinates_invert_rotation() {
        for chart in [SlipChart::planar(), SlipChart::upright(), SlipChart::new(crate::model::chart::euler_zxz(0.3, 2.0, -1.0))] {
            for (g, a, b) in [(0.3, 0.2, -0.1), (-7.0, 1.5, 2.0), (12.0, 0.0, 0.0), (1.0, -2.9, 0.4)] {
                let q = chart.rotation(g, a, b);
                let x = chart.coordinates(&q, g + 0.4).unwrap();
                assert!((x - Vector3::new(g, a, b)).amax() < 1e-12, "{x} vs {g} {a} {b}");
            }
        }
        // the singular direction is refused
        assert!(SlipChart::planar().coordinates(&Matrix3::identity(), 0.0).is_none());
        // a chart avoiding planar motion at theta = pi is the planar chart, and
        // its base turns b = Q_0^T e_z to e_z
        let planar: Vec<_> = (0..8).map(|i| rot_z(i as f64) * rot_x(PI)).collect();
        let (c, margin) = SlipChart::avoiding(planar.iter());
        assert!((margin - PI).abs() < 1e-12 && (c.base - SlipChart::planar().base).amax() < 1e-12);
        let tilted = [crate::model::chart::euler_zxz(0.2, 1.0, 0.3), crate::model::chart::euler_zxz(2.0, 2.5, -1.0)];
        let (c, margin) = SlipChart::avoiding(tilted.iter());
        for q in &tilted {
            let x = c.coordinates(q, 0.0).unwrap();
            assert!(PI - x[1].hypot(x[2]) >= margin - 1e-9, "swing {} margin {margin}", x[1].hypot(x[2]));
        }
    }

    /// The closed-form `slip_linearization` against five independent
    /// `Dual64` sweeps of the whole field (the resistance recomputed in every
    /// direction), both variants, at states across the chart (the series
    /// branch of the SO(3) coefficients at small swing, near the swing
    /// limit) and through large `omega`, to 1e-13 relative.
    #[test]
    fn slip_linearization_matches_dual_sweeps() {
        use crate::model::scalar::seeded;
        for variant in ModelVariant::ALL {
            for alpha in [0.2, 1.0, 3.0] {
                let sw = Swimmer::new(Params::paper_simplified(alpha, 0.7).unwrap(), variant).unwrap();
                for chart in [SlipChart::planar(), SlipChart::new(crate::model::chart::euler_zxz(0.3, 1.1, -0.4))] {
                    for (x, om) in [
                        (Vector4::new(0.1, -0.2, 0.3, 0.4), 0.7),
                        (Vector4::new(-7.0, 1.5, 2.0, -1.3), 15.0),
                        (Vector4::new(0.0, 0.0, 0.0, 0.05), 2.0),
                        (Vector4::new(2.5, 1e-9, -2e-9, 0.9), 0.3),
                        (Vector4::new(-0.4, 0.3, -0.35, -0.2), 5.0),
                        (Vector4::new(0.7, 2.9, -0.8, 0.3), 1.5),
                    ] {
                        let (f, fx, fp) = sw.slip_linearization(&chart, &x, om).unwrap();
                        let f0 = sw.slip_field_at(&chart, &x, om).unwrap();
                        assert!((f - f0).amax() <= 1e-14 * f0.amax().max(1.0), "f {f} vs {f0}");
                        let scale = fx.amax().max(fp.amax()).max(1.0);
                        for j in 0..5 {
                            let (xd, od) = seeded(&x, om, j);
                            let col = sw.slip_field_at(&chart, &xd, od).unwrap().map(|d| d.eps);
                            let ours = if j < 4 { fx.column(j).into_owned() } else { fp };
                            assert!((ours - col).amax() <= 1e-13 * scale, "{variant:?} alpha {alpha} x {x} column {j}: {ours} vs {col}");
                        }
                    }
                }
            }
        }
        let sw = Swimmer::new(Params::paper_simplified(1.0, 0.7).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        assert!(sw.slip_linearization(&SlipChart::planar(), &Vector4::new(f64::NAN, 0.0, 0.0, 0.0), 1.0).is_err());
        assert!(sw.slip_linearization(&SlipChart::planar(), &Vector4::new(0.0, 3.5, 0.0, 0.0), 1.0).is_err());
    }

    /// The field reproduces the body angular velocity: `Q^T dQ/dt = [w]`,
    /// with `dQ/dt` from a dual-number derivative of the chart along `x'`.
    #[test]
    fn field_reproduces_angular_velocity() {
        use num_dual::Dual64;
        let sw = Swimmer::new(Params::paper_simplified(0.7, 2.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        let chart = SlipChart::planar();
        for x in [Vector4::new(0.4, 0.3, -0.2, 0.5), Vector4::new(-3.0, 2.0, 1.5, -1.0), Vector4::new(0.0, 0.0, 0.0, 0.2)] {
            let f = sw.slip_field_at(&chart, &x, 2.0).unwrap();
            let q = chart.rotation(x[0], x[1], x[2]);
            let w = sw.body_rates_at(&q, x[3], 2.0).unwrap().w_rel;
            let xd: Vec<Dual64> = (0..3).map(|i| Dual64::new(x[i], f[i])).collect();
            let qd = chart.rotation(xd[0], xd[1], xd[2]).map(|d| d.eps);
            let k = q.transpose() * qd;
            assert!((k - hat(&w)).amax() < 1e-12 * w.amax().max(1.0), "{k} vs {}", hat(&w));
        }
    }
}
