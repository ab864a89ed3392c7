//! Small dense kernels generic over the dual scalar: the Jacobian `f_x` by
//! nested dual numbers, and Gaussian elimination (real and complex) of the
//! bordered systems, so that the test functions themselves can be
//! differentiated by the engine's dual-number sweeps.

use super::super::problem::{DualScalar, StateDim};
use super::problem2::Problem2;
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, OVector};
use num_dual::Dual;

/// `f(x, p1, p2)` and `f_x` (row-major `n × n`) at a (dual) point: `n`
/// passes of the residual in `Dual<D>`.
pub(crate) fn value_and_jacobian<P: Problem2, D: DualScalar>(
    problem: &P,
    x: &OVector<D, P::N>,
    p1: D,
    p2: D,
) -> (OVector<D, P::N>, Vec<D>)
where
    DefaultAllocator: Allocator<P::N>,
{
    let n = x.nrows();
    let mut jac = vec![D::zero(); n * n];
    let mut xd: OVector<Dual<D>, P::N> = x.map(|v| Dual::new(v, D::zero()));
    let q1 = Dual::new(p1, D::zero());
    let q2 = Dual::new(p2, D::zero());
    let mut f = x.clone();
    for j in 0..n {
        xd[j].eps = D::one();
        let r = problem.residual2(&xd, q1, q2);
        xd[j].eps = D::zero();
        for i in 0..n {
            jac[i * n + j] = r[i].eps;
            if j == 0 {
                f[i] = r[i].re;
            }
        }
    }
    (f, jac)
}

/// Solve the square system `a y = rhs` (row-major, size `m`) by Gaussian
/// elimination with partial pivoting on the real parts; `None` if a pivot
/// vanishes or is not finite.
pub(crate) fn solve<D: DualScalar>(mut a: Vec<D>, mut rhs: Vec<D>, m: usize) -> Option<Vec<D>> {
    for k in 0..m {
        let piv = (k..m).max_by(|&i, &j| a[i * m + k].re().abs().total_cmp(&a[j * m + k].re().abs()))?;
        let pv = a[piv * m + k];
        if !(pv.re().is_finite() && pv.re() != 0.0) {
            return None;
        }
        if piv != k {
            for j in 0..m {
                a.swap(k * m + j, piv * m + j);
            }
            rhs.swap(k, piv);
        }
        let inv = pv.recip();
        for i in k + 1..m {
            // (no skip on a zero multiplier: dual numbers compare by their
            // real parts only, and the derivative parts must be eliminated too)
            let l = a[i * m + k] * inv;
            for j in k..m {
                let t = a[k * m + j];
                a[i * m + j] -= l * t;
            }
            let t = rhs[k];
            rhs[i] -= l * t;
        }
    }
    for k in (0..m).rev() {
        let mut s = rhs[k];
        for j in k + 1..m {
            s -= a[k * m + j] * rhs[j];
        }
        rhs[k] = s / a[k * m + k];
    }
    Some(rhs)
}

/// Solve the complex system `(ar + i ai) y = rr + i ri` (row-major, size
/// `m`) by complex Gaussian elimination with partial pivoting on the moduli
/// of the real parts (a quarter of the flops of the real system of size
/// `2m`); `None` if a pivot vanishes or is not finite. Returns `(yr, yi)`.
pub(crate) fn solve_complex<D: DualScalar>(ar: &[D], ai: &[D], rr: &[D], ri: &[D], m: usize) -> Option<(Vec<D>, Vec<D>)> {
    let (mut ar, mut ai, mut yr, mut yi) = (ar.to_vec(), ai.to_vec(), rr.to_vec(), ri.to_vec());
    // 1 / (pr + i pi)
    let inv = |pr: D, pi: D| {
        let d = pr * pr + pi * pi;
        (d.re().is_finite() && d.re() != 0.0).then(|| (pr / d, -pi / d))
    };
    for k in 0..m {
        let modulus = |i: usize| ar[i * m + k].re().hypot(ai[i * m + k].re());
        let piv = (k..m).max_by(|&i, &j| modulus(i).total_cmp(&modulus(j)))?;
        if piv != k {
            for j in 0..m {
                ar.swap(k * m + j, piv * m + j);
                ai.swap(k * m + j, piv * m + j);
            }
            yr.swap(k, piv);
            yi.swap(k, piv);
        }
        let (qr, qi) = inv(ar[k * m + k], ai[k * m + k])?;
        for i in k + 1..m {
            // (no skip on a zero multiplier: dual numbers compare by their real parts only)
            let (xr, xi) = (ar[i * m + k], ai[i * m + k]);
            let (lr, li) = (xr * qr - xi * qi, xr * qi + xi * qr);
            for j in k..m {
                let (tr, ti) = (ar[k * m + j], ai[k * m + j]);
                ar[i * m + j] -= lr * tr - li * ti;
                ai[i * m + j] -= lr * ti + li * tr;
            }
            let (tr, ti) = (yr[k], yi[k]);
            yr[i] -= lr * tr - li * ti;
            yi[i] -= lr * ti + li * tr;
        }
    }
    for k in (0..m).rev() {
        let (mut sr, mut si) = (yr[k], yi[k]);
        for j in k + 1..m {
            let (tr, ti, ur, ui) = (ar[k * m + j], ai[k * m + j], yr[j], yi[j]);
            sr -= tr * ur - ti * ui;
            si -= tr * ui + ti * ur;
        }
        let (qr, qi) = inv(ar[k * m + k], ai[k * m + k])?;
        yr[k] = sr * qr - si * qi;
        yi[k] = sr * qi + si * qr;
    }
    Some((yr, yi))
}

/// Bordered solve `[[a, b], [cᵀ, 0]] (v, σ) = (0, 1)` for an `n × n` block `a`
/// (row-major); returns `(v, σ)`.
pub(crate) fn bordered_sigma<D: DualScalar>(a: &[D], b: &[f64], c: &[f64], n: usize) -> Option<(Vec<D>, D)> {
    let m = n + 1;
    let mut mat = vec![D::zero(); m * m];
    for i in 0..n {
        for j in 0..n {
            mat[i * m + j] = a[i * n + j];
        }
        mat[i * m + n] = D::from(b[i]);
        mat[n * m + i] = D::from(c[i]);
    }
    let mut rhs = vec![D::zero(); m];
    rhs[n] = D::one();
    let y = solve(mat, rhs, m)?;
    Some((y[..n].to_vec(), y[n]))
}

/// Complex bordered solve `[[a − iωI, b], [cᴴ, 0]] (v, σ) = (0, 1)` with real
/// `a` (row-major), complex borders `b = br + i bi`, `c = cr + i ci`; returns
/// `(v_re, v_im, σ_re, σ_im)`.
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub(crate) fn bordered_sigma_complex<D: DualScalar>(
    a: &[D],
    omega: D,
    br: &[f64],
    bi: &[f64],
    cr: &[f64],
    ci: &[f64],
    n: usize,
) -> Option<(Vec<D>, Vec<D>, D, D)> {
    let m = n + 1;
    let mut mr = vec![D::zero(); m * m];
    let mut mi = vec![D::zero(); m * m];
    for i in 0..n {
        for j in 0..n {
            mr[i * m + j] = a[i * n + j];
        }
        mi[i * m + i] = -omega;
        mr[i * m + n] = D::from(br[i]);
        mi[i * m + n] = D::from(bi[i]);
        // cᴴ = conj(c)ᵀ
        mr[n * m + i] = D::from(cr[i]);
        mi[n * m + i] = D::from(-ci[i]);
    }
    let mut rr = vec![D::zero(); m];
    rr[n] = D::one();
    let ri = vec![D::zero(); m];
    let (yr, yi) = solve_complex(&mr, &mi, &rr, &ri, m)?;
    Some((yr[..n].to_vec(), yi[..n].to_vec(), yr[n], yi[n]))
}

/// Left null data of the bordered matrix `M = [[a − iωI, b], [cᴴ, 0]]` (real
/// `a`, row-major `n × n`): the solution `(w, σ')` of `Mᴴ (w, σ') = (0, 1)`,
/// i.e. `[[aᵀ + iωI, c], [bᴴ, 0]] (w, σ') = (0, 1)` — the complex bordered
/// solve of `aᵀ` at `−ω` with the borders exchanged. Returns `(w_re, w_im)`
/// (not normalised: with `M (v, σ) = (0, 1)` this `w` gives the derivative
/// `σ' = −wᴴ a' v` of the test function along any perturbation `a'` of `a`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn bordered_left_complex(a: &[f64], omega: f64, br: &[f64], bi: &[f64], cr: &[f64], ci: &[f64], n: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let at = transpose(a, n);
    let (wr, wi, _, _) = bordered_sigma_complex(&at, -omega, cr, ci, br, bi, n)?;
    Some((wr, wi))
}

/// The real case of [`bordered_left_complex`]: `[[aᵀ, c], [bᵀ, 0]] (w, σ') = (0, 1)`.
pub(crate) fn bordered_left(a: &[f64], b: &[f64], c: &[f64], n: usize) -> Option<Vec<f64>> {
    bordered_sigma(&transpose(a, n), c, b, n).map(|(w, _)| w)
}

fn transpose(a: &[f64], n: usize) -> Vec<f64> {
    let mut t = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            t[j * n + i] = a[i * n + j];
        }
    }
    t
}

/// `OVector` of the problem's dimension from the first `n` entries of `z`.
pub(crate) fn head<N: StateDim, D: DualScalar>(nd: N, z: &[D]) -> OVector<D, N>
where
    DefaultAllocator: Allocator<N>,
{
    OVector::<D, N>::from_iterator_generic(nd, nalgebra::U1, z.iter().copied())
}
