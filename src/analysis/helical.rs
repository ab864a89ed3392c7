//! Linear stability along the closed-form helical branch (`h = 0`), and the
//! step-out located on it.
//!
//! For `h = 0` every helical state is explicit in the joint angle `delta`
//! ([`crate::branches::HelicalClosedForm`]): `omega(delta)` and the Euler
//! state. The Jacobian `J(delta)` of the rotating-frame field is taken in an
//! exponential chart centred at that state ([`Swimmer::regular_linearization`],
//! exact), so stability is a function of one variable. With the
//! characteristic polynomial `lambda^4 + a_1 lambda^3 + a_2 lambda^2 + a_3 lambda + a_4`
//! (Faddeev–LeVerrier), a complex pair crosses the imaginary axis exactly
//! where the Hurwitz determinant
//!
//! `Delta_3 = a_1 a_2 a_3 - a_3^2 - a_1^2 a_4`
//!
//! vanishes with `a_1, a_3, a_4 > 0` (the Hopf defining equation of a 4x4,
//! crossing frequency `omega_H = sqrt(a_3 / a_1)`). A Hopf step-out is the
//! root of `Delta_3(delta)`, located by the bracketed root finder to rounding;
//! this needs no continuation and no eigenvalue pairing.

use super::error::AnalysisError;
use crate::branches::{find_root_scaled, BranchError, HelicalClosedForm, RootTolerance, Twin};
use crate::model::chart::euler_zxz;
use crate::model::{ExpChart, Swimmer};
use nalgebra::{Complex, Matrix3, Matrix4, Vector4};

/// Linearisation of the model at one closed-form helical state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HelicalLinearization {
    /// Joint angle `delta` (rad).
    pub delta: f64,
    /// `omega(delta)` (units `1/t_m`).
    pub omega: f64,
    /// Head orientation `euler_zxz(beta, theta, psi)` relative to the rotating frame.
    pub rotation: Matrix3<f64>,
    /// Jacobian of the regular-chart field at the state, chart centred there (units `1/t_m`).
    pub jacobian: Matrix4<f64>,
}

impl HelicalLinearization {
    /// The closed-form state of twin `twin` at `delta` and its exact Jacobian.
    /// Fails when the state does not exist at `delta` (or `h != 0`).
    pub fn new(sw: &Swimmer, delta: f64, twin: Twin) -> Result<Self, AnalysisError> {
        let cf = HelicalClosedForm::<f64>::new(sw, delta, twin)?;
        if !cf.exists() {
            return Err(BranchError::OutOfDomain { condition: "|K| <= 1 and |alpha delta/(omega r_dz)| <= 1", name: "delta", value: delta }.into());
        }
        let q = cf.state();
        let rotation = euler_zxz(q[0], q[1], q[2]);
        let omega = cf.omega();
        let (_, jacobian, _) = sw.regular_linearization(&ExpChart::new(rotation), &Vector4::new(0.0, 0.0, 0.0, delta), omega)?;
        Ok(HelicalLinearization { delta, omega, rotation, jacobian })
    }

    /// `(a_1, a_2, a_3, a_4)` of `det(lambda I - J)`.
    pub fn characteristic(&self) -> [f64; 4] {
        characteristic_polynomial(&self.balanced())
    }

    /// The Jacobian balanced by a diagonal similarity of powers of 2
    /// (Parlett–Reinsch, nalgebra's `balance_parlett_reinsch`): the same
    /// eigenvalues, and a norm of order `omega` instead of `omega^2` on the
    /// helical branch at large `omega`, so that the rounding error of the
    /// weak pair's real part (`~ -C/omega^2`) stays far below it.
    pub fn balanced(&self) -> Matrix4<f64> {
        let mut b = self.jacobian;
        nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
        b
    }

    /// Eigenvalues (of [`Self::balanced`]), ascending real part.
    pub fn eigenvalues(&self) -> [Complex<f64>; 4] {
        let ev = self.balanced().complex_eigenvalues();
        let mut v = [ev[0], ev[1], ev[2], ev[3]];
        v.sort_by(|a, b| a.re.total_cmp(&b.re));
        v
    }

    /// Number of eigenvalues with positive real part, by the Routh–Hurwitz
    /// sign changes of `(1, a_1, Delta_2/a_1, Delta_3/Delta_2, a_4)`.
    pub fn n_unstable(&self) -> usize {
        routh_unstable(&self.characteristic())
    }

    /// `(Delta_3, its rounding scale)` (see the module documentation).
    pub fn hurwitz(&self) -> (f64, f64) {
        hurwitz_3(&self.characteristic())
    }
}

/// `(a_1, a_2, a_3, a_4)` with `det(lambda I - m) = lambda^4 + a_1 lambda^3 + a_2 lambda^2 + a_3 lambda + a_4`
/// (Faddeev–LeVerrier recursion).
pub fn characteristic_polynomial(m: &Matrix4<f64>) -> [f64; 4] {
    let id = Matrix4::<f64>::identity();
    let mut mk = id;
    let mut a = [0.0; 4];
    for k in 1..=4 {
        let am = m * mk;
        a[k - 1] = -am.trace() / k as f64;
        mk = am + id * a[k - 1];
    }
    a
}

pub use crate::continuation::{hurwitz_3, routh_unstable};

/// A Hopf point of the closed-form helical branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedFormHopf {
    /// `omega_H` (units `1/t_m`).
    pub omega: f64,
    /// Joint angle there (rad).
    pub delta: f64,
    /// Crossing frequency `sqrt(a_3 / a_1)` (units `1/t_m`).
    pub imag: f64,
    /// Estimated error of `omega`: `|Delta_3| / |dDelta_3/d delta| |d omega / d delta|`
    /// plus the rounding of `omega` itself.
    pub accuracy: f64,
}

/// The Hopf point of twin `twin` with `delta` between `d_a` and `d_b`
/// (`Delta_3` must change sign there), by bracketed root finding on `Delta_3(delta)`.
pub fn locate_hopf(sw: &Swimmer, twin: Twin, d_a: f64, d_b: f64) -> Result<ClosedFormHopf, AnalysisError> {
    let f = |d: f64| match HelicalLinearization::new(sw, d, twin) {
        Ok(l) => l.hurwitz(),
        Err(_) => (f64::NAN, 0.0),
    };
    let tol = RootTolerance { x_rel: 2.0 * f64::EPSILON, ..RootTolerance::default() };
    let d = find_root_scaled(f, d_a.min(d_b), d_a.max(d_b), tol)?;
    let l = HelicalLinearization::new(sw, d, twin)?;
    let a = l.characteristic();
    if !(a[0] > 0.0 && a[2] > 0.0 && a[3] > 0.0) {
        return Err(AnalysisError::InvalidSettings { field: "delta bracket", reason: "Delta_3 = 0 there is a neutral saddle, not a Hopf point" });
    }
    // error estimate: Newton correction in delta mapped to omega, by central differences
    let h = 1e-6 * d;
    let (lp, lm) = (HelicalLinearization::new(sw, d + h, twin)?, HelicalLinearization::new(sw, d - h, twin)?);
    let dd3 = (lp.hurwitz().0 - lm.hurwitz().0) / (2.0 * h);
    let dw = (lp.omega - lm.omega) / (2.0 * h);
    let (d3, _) = l.hurwitz();
    let accuracy = (d3 / dd3).abs() * dw.abs() + (d * f64::EPSILON * dw.abs()) + 4.0 * f64::EPSILON * l.omega;
    Ok(ClosedFormHopf { omega: l.omega, delta: d, imag: (a[2] / a[0]).sqrt(), accuracy })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Block-diagonal matrix with eigenvalues `re ± i im` and `r1`, `r2`.
    fn blocks(re: f64, im: f64, r1: f64, r2: f64) -> Matrix4<f64> {
        Matrix4::new(re, im, 0.0, 0.0, -im, re, 0.0, 0.0, 0.0, 0.0, r1, 0.0, 0.0, 0.0, 0.0, r2)
    }

    #[test]
    fn characteristic_polynomial_of_known_spectra() {
        // (l-1)(l-2)(l-3)(l-4) = l^4 - 10 l^3 + 35 l^2 - 50 l + 24
        let a = characteristic_polynomial(&Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, 2.0, 3.0, 4.0)));
        for (x, y) in a.iter().zip([-10.0, 35.0, -50.0, 24.0]) {
            assert!((x - y).abs() < 1e-12, "{a:?}");
        }
        // the Routh count equals the number of eigenvalues with Re > 0
        assert_eq!(routh_unstable(&characteristic_polynomial(&blocks(-1.0, 2.0, -3.0, -0.5))), 0);
        assert_eq!(routh_unstable(&characteristic_polynomial(&blocks(-1.0, 2.0, -3.0, 0.5))), 1);
        assert_eq!(routh_unstable(&characteristic_polynomial(&blocks(0.1, 1.0, -2.0, -5.0))), 2);
        // Delta_3 vanishes with a pair on the imaginary axis and changes sign across it
        let (d0, scale) = hurwitz_3(&characteristic_polynomial(&blocks(0.0, 1.5, -2.0, -3.0)));
        assert!(d0.abs() <= 1e-13 * scale, "{d0} {scale}");
        let (dm, _) = hurwitz_3(&characteristic_polynomial(&blocks(-0.01, 1.5, -2.0, -3.0)));
        let (dp, _) = hurwitz_3(&characteristic_polynomial(&blocks(0.01, 1.5, -2.0, -3.0)));
        assert!(dm > 0.0 && dp < 0.0, "{dm} {dp}");
    }
}
