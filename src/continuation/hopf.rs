//! First Lyapunov coefficient of a Hopf point (Kuznetsov's formula).

use super::derivatives::{complex_second_derivative, complex_third_derivative, linearize};
use super::error::{ContinuationError, Result};
use super::linalg::Lu;
use super::problem::{DimAllocator, Problem};
use nalgebra::{Complex, DMatrix, DVector, DefaultAllocator, OVector, U1};

pub(crate) fn null_vector(m: DMatrix<Complex<f64>>) -> Result<DVector<Complex<f64>>> {
    let n = m.nrows();
    let svd = m.try_svd(false, true, 1e-15, 10_000).ok_or_else(|| ContinuationError::EigenFailed {
        reason: "SVD for the Hopf eigenvectors did not converge".into(),
    })?;
    let vt = svd.v_t.ok_or_else(|| ContinuationError::EigenFailed { reason: "SVD without V".into() })?;
    let k = (0..n)
        .min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]))
        .ok_or_else(|| ContinuationError::EigenFailed { reason: "empty matrix".into() })?;
    // v_t = Vᴴ, so the right singular vector is the conjugate of row k.
    Ok(DVector::from_iterator(n, vt.row(k).iter().map(|c| c.conj())))
}

fn cdot(p: &DVector<Complex<f64>>, v: &DVector<Complex<f64>>) -> Complex<f64> {
    p.iter().zip(v.iter()).map(|(a, b)| a.conj() * b).sum()
}

/// First Lyapunov coefficient `l1` at a Hopf point `(x, p)` with critical
/// eigenvalues `±iω`, `ω > 0`, in Kuznetsov's normalisation
/// (*Elements of Applied Bifurcation Theory*, 3rd ed., eq. (3.20)):
///
/// ```text
/// l1 = Re[ ⟨p, C(q,q,q̄)⟩ − 2 ⟨p, B(q, A⁻¹ B(q,q̄))⟩ + ⟨p, B(q̄, (2iω I − A)⁻¹ B(q,q))⟩ ] / (2ω),
/// A q = iω q,   Aᵀ p = −iω p,   ⟨q, q⟩ = 1,   ⟨p, q⟩ = 1,   ⟨u, v⟩ = Σ ūᵢ vᵢ,
/// ```
///
/// with `A = f_x`, `B` and `C` the second and third derivatives of `f` in `x`
/// (exact, hyper-dual numbers, complex arguments by multilinearity).
/// `l1 < 0`: supercritical; `l1 > 0`: subcritical. With this normalisation
/// the normal form `x' = μx − ωy + σ x (x²+y²)`, `y' = ωx + μy + σ y (x²+y²)`
/// has `l1 = 2σ/ω` (`q = (1, −i)/√2`).
///
/// Errors: [`ContinuationError::InvalidSettings`] if `ω ≤ 0` or not finite,
/// [`ContinuationError::SingularJacobian`] if `A` or `2iωI − A` is singular,
/// [`ContinuationError::EigenFailed`] if the eigenvector SVD fails.
pub fn first_lyapunov_coefficient<P: Problem>(problem: &P, x: &OVector<f64, P::N>, p: f64, omega: f64) -> Result<f64>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    if !omega.is_finite() || omega <= 0.0 {
        return Err(ContinuationError::InvalidSettings { field: "omega", reason: "must be finite and > 0".into() });
    }
    let nd = problem.dim();
    let n = x.nrows();
    let lin = linearize(problem, x, p);
    if !lin.is_finite() {
        return Err(ContinuationError::NonFinite { context: "Jacobian at the Hopf point" });
    }
    let a = DMatrix::<f64>::from_fn(n, n, |i, j| lin.fx[(i, j)]);
    let iw = Complex::new(0.0, omega);
    let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| Complex::from(a[(i, j)]) - if i == j { iw } else { Complex::from(0.0) });
    let mt = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| Complex::from(a[(j, i)]) + if i == j { iw } else { Complex::from(0.0) });
    let mut q = null_vector(m)?;
    let mut pv = null_vector(mt)?;
    let qn = q.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
    q /= Complex::from(qn);
    let c = cdot(&pv, &q);
    if c.norm() == 0.0 || !c.re.is_finite() {
        return Err(ContinuationError::SingularJacobian { context: "⟨p, q⟩ = 0 at the Hopf point" });
    }
    pv /= c.conj();
    let to_o = |v: &DVector<Complex<f64>>| OVector::<Complex<f64>, P::N>::from_iterator_generic(nd, U1, v.iter().copied());
    let to_d = |v: &OVector<Complex<f64>, P::N>| DVector::from_iterator(n, v.iter().copied());
    let qo = to_o(&q);
    let qbo = qo.map(|c| c.conj());
    // h11 = A⁻¹ B(q, q̄)  (real)
    let bqqb = complex_second_derivative(problem, x, p, &qo, &qbo);
    let lu = Lu::new(lin.fx.clone(), "f_x at the Hopf point")?;
    let h11 = lu.solve(&bqqb.map(|c| c.re));
    let h11c = h11.map(Complex::from);
    let b_q_h11 = to_d(&complex_second_derivative(problem, x, p, &qo, &h11c));
    // h20 = (2iω I − A)⁻¹ B(q, q)
    let bqq = to_d(&complex_second_derivative(problem, x, p, &qo, &qo));
    let m2 = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
        (if i == j { Complex::new(0.0, 2.0 * omega) } else { Complex::from(0.0) }) - Complex::from(a[(i, j)])
    });
    let h20 = m2
        .lu()
        .solve(&bqq)
        .ok_or(ContinuationError::SingularJacobian { context: "2iωI − A at the Hopf point" })?;
    let b_qb_h20 = to_d(&complex_second_derivative(problem, x, p, &qbo, &to_o(&h20)));
    let cqqqb = to_d(&complex_third_derivative(problem, x, p, &qo, &qo, &qbo));
    let val = cdot(&pv, &cqqqb) - cdot(&pv, &b_q_h11) * 2.0 + cdot(&pv, &b_qb_h20);
    let l1 = val.re / (2.0 * omega);
    if !l1.is_finite() {
        return Err(ContinuationError::NonFinite { context: "first Lyapunov coefficient" });
    }
    Ok(l1)
}
