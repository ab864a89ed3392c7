//! The Hopf test function `φ_H = det(2A ⊙ I)` (bialternate product), which
//! vanishes exactly where two eigenvalues of `A = f_x` sum to zero:
//!
//! ```text
//! det(2A ⊙ I) = Π_{i<j} (λᵢ + λⱼ).
//! ```
//!
//! A complex pair `λ, λ̄` contributes the real factor `2 Re λ`, so `φ_H`
//! changes sign when a pair crosses the imaginary axis (Hopf) *whatever
//! happens to the pairing* within a step: the factor of a pair that collides
//! into two real eigenvalues `μ₁, μ₂` continues as `μ₁ + μ₂` (the trace of
//! the invariant subspace), a polynomial in the entries of `A`. A real pair
//! `λ, −λ` (a neutral saddle) is also a zero; the caller tells the two apart
//! from the eigenvalues at the located point.
//!
//! For `n ≤` [`BIALTERNATE_MAX_N`] the value is the determinant of the
//! `n(n−1)/2`-square bialternate matrix (Govaerts, *Numerical methods for
//! bifurcations of dynamical equilibria*, SIAM 2000, §4.4.4; as in MatCont),
//! by LU. For larger `n` the same product is evaluated from the eigenvalues
//! (in logarithmic form), and its sign by counting the negative factors.

use super::linalg::Lu;
use super::problem::{DimAllocator, StateDim};
use super::stability::{im_floor, is_complex};
use nalgebra::{Complex, DMatrix, DefaultAllocator, OMatrix, OVector};

/// Largest state dimension for which the bialternate matrix is formed
/// (`n(n−1)/2 = 66` rows); above it the product comes from the eigenvalues.
pub const BIALTERNATE_MAX_N: usize = 12;

/// `2A ⊙ I` for a square `A` (`n ≥ 2`), rows and columns indexed by the pairs
/// `(p, q)`, `p > q`, in the order `(1,0), (2,0), (2,1), (3,0), …`:
///
/// ```text
/// (2A⊙I)_{(p,q),(r,s)} = a_pp + a_qq   if r = p, s = q
///                      = a_qs          if r = p, s ≠ q
///                      = a_pr          if r ≠ p, s = q
///                      = −a_ps         if r = q
///                      = −a_qr         if s = p
///                      = 0             otherwise.
/// ```
pub fn bialternate_2a<N: StateDim>(a: &OMatrix<f64, N, N>) -> DMatrix<f64>
where
    DefaultAllocator: DimAllocator<N>,
{
    let n = a.nrows();
    let pairs: Vec<(usize, usize)> = (1..n).flat_map(|p| (0..p).map(move |q| (p, q))).collect();
    let m = pairs.len();
    DMatrix::from_fn(m, m, |i, j| {
        let (p, q) = pairs[i];
        let (r, s) = pairs[j];
        if r == p && s == q {
            a[(p, p)] + a[(q, q)]
        } else if r == p {
            a[(q, s)]
        } else if s == q {
            a[(p, r)]
        } else if r == q {
            -a[(p, s)]
        } else if s == p {
            -a[(q, r)]
        } else {
            0.0
        }
    })
}

/// Sign of `Π_{i<j} (λᵢ + λⱼ)` from the eigenvalues, `+1` or `−1` (a factor
/// that is exactly zero counts as positive, so that a zero met exactly at
/// a point is reported once, by the step that ends there). Products of complex-conjugate factors are
/// positive, so the sign is that of `Π Re λ` over the complex pairs
/// (`Im λ > 0`) times `Π (μᵢ + μⱼ)` over the pairs of real eigenvalues
/// (`O(n log n)`).
pub fn hopf_test_sign<N: StateDim>(ev: &OVector<Complex<f64>, N>) -> f64
where
    DefaultAllocator: DimAllocator<N>,
{
    let mut sign = 1.0;
    let mut real: Vec<f64> = Vec::with_capacity(ev.len());
    let floor = im_floor(ev);
    for l in ev.iter() {
        if is_complex(l, floor) {
            if l.im > 0.0 {
                if l.re < 0.0 {
                    sign = -sign;
                }
            }
        } else {
            real.push(l.re);
        }
    }
    real.sort_by(f64::total_cmp);
    // Pairs i < j with μᵢ + μⱼ < 0 (two pointers on the sorted list).
    let (mut lo, mut hi) = (0usize, real.len());
    let mut negative = 0usize;
    while lo + 1 < hi {
        let s = real[lo] + real[hi - 1];
        if s < 0.0 {
            // real[lo] + real[j] < 0 for every j in (lo, hi)
            negative += hi - 1 - lo;
            lo += 1;
        } else {
            hi -= 1;
        }
    }
    if negative % 2 == 1 {
        -sign
    } else {
        sign
    }
}

/// `(sign, ln|φ_H|)` of `φ_H = det(2A ⊙ I) = Π_{i<j} (λᵢ + λⱼ)`: from the LU of
/// the bialternate matrix for `2 ≤ n ≤` [`BIALTERNATE_MAX_N`], from the
/// eigenvalues `ev` of `A` otherwise. For `n = 1` there is no pair:
/// `(1, 0)`.
pub fn hopf_test<N: StateDim>(a: &OMatrix<f64, N, N>, ev: &OVector<Complex<f64>, N>) -> (f64, f64)
where
    DefaultAllocator: DimAllocator<N>,
{
    let n = a.nrows();
    if n < 2 {
        return (1.0, 0.0);
    }
    if n <= BIALTERNATE_MAX_N {
        return match Lu::new(bialternate_2a(a), "bialternate product") {
            Ok(lu) => (lu.det_sign(), lu.log_abs_det()),
            Err(_) => (0.0, f64::NEG_INFINITY),
        };
    }
    let sign = hopf_test_sign(ev);
    let mut log = 0.0;
    for i in 0..n {
        for j in (i + 1)..n {
            log += (ev[i] + ev[j]).norm().ln();
        }
    }
    (sign, log)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

    fn product<const N: usize>(ev: &[Complex<f64>]) -> f64 {
        let mut p = Complex::new(1.0, 0.0);
        for i in 0..N {
            for j in (i + 1)..N {
                p *= ev[i] + ev[j];
            }
        }
        p.re
    }

    #[test]
    fn det_is_the_product_of_pair_sums() {
        // independent: eigenvalues of a block matrix built from chosen ones
        let cases: [[f64; 4]; 3] = [[0.3, -1.2, 0.7, 2.0], [-0.5, -0.4, 1.1, -3.0], [0.2, 0.9, -0.9, 0.05]];
        for c in cases {
            // complex pair c0 ± i c1, real c2, c3, conjugated by a fixed matrix
            let d = Matrix4::new(c[0], -c[1], 0.0, 0.0, c[1], c[0], 0.0, 0.0, 0.0, 0.0, c[2], 1.0, 0.0, 0.0, 0.0, c[3]);
            let t = Matrix4::new(1.0, 0.2, -0.3, 0.1, 0.0, 1.0, 0.5, -0.2, 0.3, 0.0, 1.0, 0.4, -0.1, 0.2, 0.0, 1.0);
            let a = t * d * t.try_inverse().unwrap();
            let ev = [Complex::new(c[0], c[1]), Complex::new(c[0], -c[1]), Complex::new(c[2], 0.0), Complex::new(c[3], 0.0)];
            let exact = product::<4>(&ev);
            let (s, l) = hopf_test(&a, &Vector4::from_iterator(ev));
            let got = s * l.exp();
            assert!((got - exact).abs() <= 1e-12 * exact.abs().max(1.0), "{got} vs {exact}");
            assert_eq!(hopf_test_sign(&Vector4::from_iterator(ev)), exact.signum());
        }
        let a = Matrix3::new(1.0, 2.0, 0.0, -1.0, 0.5, 3.0, 0.0, 0.2, -2.0);
        let ev = Vector3::from_iterator(a.complex_eigenvalues().iter().copied());
        let exact = product::<3>(ev.as_slice());
        let (s, l) = hopf_test(&a, &ev);
        assert!((s * l.exp() - exact).abs() < 1e-12 * exact.abs());
    }
}
