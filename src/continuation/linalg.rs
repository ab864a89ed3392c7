//! Small dense linear algebra used by the engine: an LU factorisation with
//! partial pivoting that also reports `sign(det)` and `ln|det|` (needed by the
//! branch-point test function), the weighted inner product, and the bordered
//! (extended) Jacobian.

use super::error::{ContinuationError, Result};
use super::problem::{DimAllocator, StateDim};
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, U1};

/// LU factorisation `P A = L U` with partial pivoting (column-major, right-looking).
#[derive(Clone, Debug)]
pub struct Lu<D: Dim>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    lu: OMatrix<f64, D, D>,
    perm: OVector<usize, D>,
    sign: f64,
}

impl<D: Dim> Lu<D>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    /// Factor `a`. Fails with [`ContinuationError::NonFinite`] on NaN/inf entries and
    /// with [`ContinuationError::SingularJacobian`] if a pivot is below
    /// `4 n ε max|a_ij|` (numerically singular).
    pub fn new(mut a: OMatrix<f64, D, D>, context: &'static str) -> Result<Self> {
        let n = a.nrows();
        let mut scale = 0.0f64;
        for v in a.as_slice() {
            if !v.is_finite() {
                return Err(ContinuationError::NonFinite { context });
            }
            // finite entries: a plain comparison (no NaN handling of f64::max)
            if v.abs() > scale {
                scale = v.abs();
            }
        }
        let threshold = 4.0 * (n as f64) * f64::EPSILON * scale;
        let (rows, _) = a.shape_generic();
        let mut perm = OVector::<usize, D>::from_iterator_generic(rows, U1, 0..n);
        let mut sign = 1.0;
        if scale == 0.0 {
            return Err(ContinuationError::SingularJacobian { context });
        }
        // column-major storage: entry (i, j) at i + j n
        let m = a.as_mut_slice();
        // the engine's sizes (the swimmer's f_x and its bordered matrix) with
        // the loop bounds known at compile time: the same operations in the
        // same order, so the same factors bit for bit
        let fixed = match n {
            4 => Some(factor_fixed::<4>(m, perm.as_mut_slice(), threshold)),
            5 => Some(factor_fixed::<5>(m, perm.as_mut_slice(), threshold)),
            _ => None,
        };
        if let Some(sign) = fixed {
            let sign = sign.ok_or(ContinuationError::SingularJacobian { context })?;
            return Ok(Lu { lu: a, perm, sign });
        }
        for k in 0..n {
            let (left, right) = m.split_at_mut((k + 1) * n);
            let colk = &mut left[k * n..];
            let mut piv = k;
            let mut best = colk[k].abs();
            for (i, v) in colk.iter().enumerate().skip(k + 1) {
                if v.abs() > best {
                    best = v.abs();
                    piv = i;
                }
            }
            if best <= threshold {
                return Err(ContinuationError::SingularJacobian { context });
            }
            if piv != k {
                for col in left.chunks_exact_mut(n).chain(right.chunks_exact_mut(n)) {
                    col.swap(piv, k);
                }
                perm.swap_rows(piv, k);
                sign = -sign;
            }
            let colk = &mut left[k * n..];
            let pivot = colk[k];
            if pivot < 0.0 {
                sign = -sign;
            }
            let inv = 1.0 / pivot;
            for v in colk[k + 1..].iter_mut() {
                *v *= inv;
            }
            let lk = &colk[k + 1..];
            for colj in right.chunks_exact_mut(n) {
                let akj = colj[k];
                if akj != 0.0 {
                    for (v, l) in colj[k + 1..].iter_mut().zip(lk) {
                        *v -= l * akj;
                    }
                }
            }
        }
        Ok(Lu { lu: a, perm, sign })
    }

    /// Solve `A y = b`.
    pub fn solve(&self, b: &OVector<f64, D>) -> OVector<f64, D> {
        let n = self.lu.nrows();
        let mut y = b.clone();
        let lu = self.lu.as_slice();
        let ys = y.as_mut_slice();
        match n {
            4 => {
                solve_fixed::<4>(lu, self.perm.as_slice(), b.as_slice(), ys);
                return y;
            }
            5 => {
                solve_fixed::<5>(lu, self.perm.as_slice(), b.as_slice(), ys);
                return y;
            }
            _ => {}
        }
        for (yi, &pi) in ys.iter_mut().zip(self.perm.iter()) {
            *yi = b[pi];
        }
        for (j, col) in lu.chunks_exact(n).enumerate() {
            let yj = ys[j];
            if yj != 0.0 {
                for (v, l) in ys[j + 1..].iter_mut().zip(&col[j + 1..]) {
                    *v -= l * yj;
                }
            }
        }
        for (j, col) in lu.chunks_exact(n).enumerate().rev() {
            ys[j] /= col[j];
            let yj = ys[j];
            if yj != 0.0 {
                for (v, u) in ys[..j].iter_mut().zip(&col[..j]) {
                    *v -= u * yj;
                }
            }
        }
        y
    }

    /// Solve `Aᵀ y = b` (`Aᵀ = Uᵀ Lᵀ P`).
    pub fn solve_transpose(&self, b: &OVector<f64, D>) -> OVector<f64, D> {
        let n = self.lu.nrows();
        let mut z = b.clone();
        for j in 0..n {
            let mut s = z[j];
            for i in 0..j {
                s -= self.lu[(i, j)] * z[i];
            }
            z[j] = s / self.lu[(j, j)];
        }
        for j in (0..n).rev() {
            let mut s = z[j];
            for i in j + 1..n {
                s -= self.lu[(i, j)] * z[i];
            }
            z[j] = s;
        }
        let mut y = z.clone();
        for i in 0..n {
            y[self.perm[i]] = z[i];
        }
        y
    }

    /// `sign(det A)` (±1).
    pub fn det_sign(&self) -> f64 {
        self.sign
    }

    /// `ln |det A|` (`Σ ln |u_kk|` over the pivots, computed on request).
    pub fn log_abs_det(&self) -> f64 {
        (0..self.lu.nrows()).fold(0.0, |s, k| s + self.lu[(k, k)].abs().ln())
    }
}

/// [`Lu::new`]'s elimination for a fixed size `N` (`m` column-major `N × N`,
/// `perm` the identity): `Some(sign(det))`, or `None` at a pivot
/// `≤ threshold`. The same operations in the same order as the generic loop.
#[inline(always)]
fn factor_fixed<const N: usize>(m: &mut [f64], perm: &mut [usize], threshold: f64) -> Option<f64> {
    let (m, perm) = (&mut m[..N * N], &mut perm[..N]);
    let mut sign = 1.0;
    for k in 0..N {
        let mut piv = k;
        let mut best = m[k + k * N].abs();
        for i in k + 1..N {
            if m[i + k * N].abs() > best {
                best = m[i + k * N].abs();
                piv = i;
            }
        }
        if best <= threshold {
            return None;
        }
        if piv != k {
            for j in 0..N {
                m.swap(piv + j * N, k + j * N);
            }
            perm.swap(piv, k);
            sign = -sign;
        }
        let pivot = m[k + k * N];
        if pivot < 0.0 {
            sign = -sign;
        }
        let inv = 1.0 / pivot;
        for i in k + 1..N {
            m[i + k * N] *= inv;
        }
        for j in k + 1..N {
            let akj = m[k + j * N];
            if akj != 0.0 {
                for i in k + 1..N {
                    m[i + j * N] -= m[i + k * N] * akj;
                }
            }
        }
    }
    Some(sign)
}

/// [`Lu::solve`] for a fixed size `N` (`y` overwritten with `A⁻¹ b`), the
/// generic loop's operations in the same order.
#[inline(always)]
fn solve_fixed<const N: usize>(lu: &[f64], perm: &[usize], b: &[f64], y: &mut [f64]) {
    let (lu, perm, y) = (&lu[..N * N], &perm[..N], &mut y[..N]);
    for i in 0..N {
        y[i] = b[perm[i]];
    }
    for j in 0..N {
        let yj = y[j];
        if yj != 0.0 {
            for i in j + 1..N {
                y[i] -= lu[i + j * N] * yj;
            }
        }
    }
    for j in (0..N).rev() {
        y[j] /= lu[j + j * N];
        let yj = y[j];
        if yj != 0.0 {
            for i in 0..j {
                y[i] -= lu[i + j * N] * yj;
            }
        }
    }
}

/// The weighted inner product `⟨(x, p), (y, q)⟩_w = (1/n) Σ wᵢ xᵢ yᵢ + θ² p q`.
#[derive(Clone, Debug)]
pub struct Weights<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// `wᵢ / n`.
    pub(crate) wx: OVector<f64, N>,
    /// `θ²`.
    pub(crate) wp: f64,
}

impl<N: StateDim> Weights<N>
where
    DefaultAllocator: DimAllocator<N>,
{
    pub(crate) fn new(w: Option<OVector<f64, N>>, n: N, theta: f64) -> Result<Self> {
        let nn = n.value();
        let w = match w {
            Some(w) => {
                if w.nrows() != nn {
                    return Err(ContinuationError::DimensionMismatch { expected: nn, got: w.nrows() });
                }
                if w.iter().any(|v| !v.is_finite() || *v <= 0.0) {
                    return Err(ContinuationError::InvalidSettings {
                        field: "state_weights",
                        reason: "must be finite and > 0".into(),
                    });
                }
                w
            }
            None => OVector::<f64, N>::from_element_generic(n, U1, 1.0),
        };
        Ok(Weights { wx: w / (nn as f64), wp: theta * theta })
    }

    /// `⟨(x, p), (y, q)⟩_w`.
    #[inline]
    pub fn dot(&self, x: &OVector<f64, N>, p: f64, y: &OVector<f64, N>, q: f64) -> f64 {
        let mut s = self.wp * p * q;
        for i in 0..x.nrows() {
            s += self.wx[i] * x[i] * y[i];
        }
        s
    }

    /// `‖(x, p)‖_w`.
    #[inline]
    pub fn norm(&self, x: &OVector<f64, N>, p: f64) -> f64 {
        self.dot(x, p, x, p).sqrt()
    }
}

/// The next number in `[0, 1)` of a 64-bit linear congruential generator
/// (Knuth's MMIX constants): fixed, reproducible start vectors and
/// perturbations.
pub(crate) fn uniform(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

/// A fixed pseudo-random vector with entries in `[-1/2, 1/2)` (from
/// [`uniform`]): a start vector with a component along every direction.
pub(crate) fn uniform_vector<N: StateDim>(nd: N, mut seed: u64) -> OVector<f64, N>
where
    DefaultAllocator: DimAllocator<N>,
{
    OVector::<f64, N>::from_fn_generic(nd, U1, |_, _| uniform(&mut seed) - 0.5)
}

/// `[[a, b], [cᵀ, d]]` of size `n + 1`.
pub(crate) fn border<N: StateDim>(
    a: &OMatrix<f64, N, N>,
    b: &OVector<f64, N>,
    c: &OVector<f64, N>,
    d: f64,
) -> OMatrix<f64, N::Ext, N::Ext>
where
    DefaultAllocator: DimAllocator<N>,
{
    let (nd, _) = a.shape_generic();
    let ext = nd.extended();
    let n = nd.value();
    let mut m = OMatrix::<f64, N::Ext, N::Ext>::zeros_generic(ext, ext);
    for j in 0..n {
        for i in 0..n {
            m[(i, j)] = a[(i, j)];
        }
        m[(n, j)] = c[j];
    }
    for i in 0..n {
        m[(i, n)] = b[i];
    }
    m[(n, n)] = d;
    m
}

/// Extended vector `(x, p)` of length `n + 1`.
pub(crate) fn extend<N: StateDim>(x: &OVector<f64, N>, p: f64) -> OVector<f64, N::Ext>
where
    DefaultAllocator: DimAllocator<N>,
{
    let (nd, _) = x.shape_generic();
    let n = nd.value();
    let mut z = OVector::<f64, N::Ext>::zeros_generic(nd.extended(), U1);
    for i in 0..n {
        z[i] = x[i];
    }
    z[n] = p;
    z
}

/// Split an extended vector into `(x, p)`.
pub(crate) fn split_ext<N: StateDim>(z: &OVector<f64, N::Ext>, nd: N) -> (OVector<f64, N>, f64)
where
    DefaultAllocator: DimAllocator<N>,
{
    let n = nd.value();
    let x = OVector::<f64, N>::from_iterator_generic(nd, U1, z.iter().take(n).copied());
    (x, z[n])
}

/// All eigenvalues of a small real square matrix: reduction to upper
/// Hessenberg form by stabilised elementary similarity transformations, then
/// Francis double-shift QR without accumulating the transformations
/// (the classic `elmhes` + `hqr` pair), exceptional shifts after 10 and 20
/// iterations, at most 30 iterations per eigenvalue. Entries must be finite
/// (checked by the caller). Returns `None` if the iteration cap is reached.
#[allow(unused_assignments, clippy::too_many_lines)]
pub fn eigenvalues_hqr<D: Dim>(m: &OMatrix<f64, D, D>) -> Option<OVector<nalgebra::Complex<f64>, D>>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    let n = m.nrows() as isize;
    let (rows, _) = m.shape_generic();
    let mut out = OVector::<nalgebra::Complex<f64>, D>::from_element_generic(rows, U1, nalgebra::Complex::new(0.0, 0.0));
    if n == 0 {
        return Some(out);
    }
    let mut a = m.clone();
    macro_rules! at {
        ($i:expr, $j:expr) => {
            a[(($i) as usize, ($j) as usize)]
        };
    }
    // elmhes
    for mm in 1..n - 1 {
        let mut x = 0.0f64;
        let mut i = mm;
        for j in mm..n {
            if at!(j, mm - 1).abs() > x.abs() {
                x = at!(j, mm - 1);
                i = j;
            }
        }
        if i != mm {
            for j in (mm - 1)..n {
                let t = at!(i, j);
                at!(i, j) = at!(mm, j);
                at!(mm, j) = t;
            }
            for j in 0..n {
                let t = at!(j, i);
                at!(j, i) = at!(j, mm);
                at!(j, mm) = t;
            }
        }
        if x != 0.0 {
            for i in mm + 1..n {
                let mut y = at!(i, mm - 1);
                if y != 0.0 {
                    y /= x;
                    at!(i, mm - 1) = y;
                    for j in mm..n {
                        let v = at!(mm, j);
                        at!(i, j) -= y * v;
                    }
                    for j in 0..n {
                        let v = at!(j, i);
                        at!(j, mm) += y * v;
                    }
                }
            }
        }
    }
    for i in 0..n {
        for j in 0..(i - 1).max(0) {
            at!(i, j) = 0.0;
        }
    }
    // hqr
    let sign = |a: f64, b: f64| if b >= 0.0 { a.abs() } else { -a.abs() };
    let mut anorm = 0.0;
    for i in 0..n {
        for j in (i - 1).max(0)..n {
            anorm += at!(i, j).abs();
        }
    }
    let mut nn = n - 1;
    let mut t = 0.0;
    let (mut p, mut q, mut r, mut s, mut w, mut x, mut y, mut z) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    while nn >= 0 {
        let mut its = 0;
        loop {
            let mut l = nn;
            while l >= 1 {
                s = at!(l - 1, l - 1).abs() + at!(l, l).abs();
                if s == 0.0 {
                    s = anorm;
                }
                if at!(l, l - 1).abs() + s == s {
                    at!(l, l - 1) = 0.0;
                    break;
                }
                l -= 1;
            }
            x = at!(nn, nn);
            if l == nn {
                out[nn as usize] = nalgebra::Complex::new(x + t, 0.0);
                nn -= 1;
            } else {
                y = at!(nn - 1, nn - 1);
                w = at!(nn, nn - 1) * at!(nn - 1, nn);
                if l == nn - 1 {
                    p = 0.5 * (y - x);
                    q = p * p + w;
                    z = q.abs().sqrt();
                    x += t;
                    if q >= 0.0 {
                        z = p + sign(z, p);
                        let mut r2 = x + z;
                        let r1 = x + z;
                        if z != 0.0 {
                            r2 = x - w / z;
                        }
                        out[(nn - 1) as usize] = nalgebra::Complex::new(r1, 0.0);
                        out[nn as usize] = nalgebra::Complex::new(r2, 0.0);
                    } else {
                        out[(nn - 1) as usize] = nalgebra::Complex::new(x + p, -z);
                        out[nn as usize] = nalgebra::Complex::new(x + p, z);
                    }
                    nn -= 2;
                } else {
                    if its >= 30 {
                        return None;
                    }
                    if its == 0 && nn - l == 3 {
                        // An active 4x4 block: the first double shift is a
                        // quadratic factor of its characteristic polynomial
                        // (Bairstow), i.e. (nearly) an exact eigenvalue pair,
                        // so the bottom 2x2 deflates after one or two steps
                        // instead of ~10 with the trailing-2x2 shifts. The
                        // eigenvalues still come from the QR iteration.
                        let l0 = l as usize;
                        let mut h = [[0.0f64; 4]; 4];
                        for (i, row) in h.iter_mut().enumerate() {
                            for (j, v) in row.iter_mut().enumerate() {
                                *v = a[(l0 + i, l0 + j)];
                            }
                        }
                        if let Some((u, v)) = quadratic_factor(&charpoly4(&h)) {
                            x = -0.5 * u;
                            y = x;
                            w = 0.25 * u * u - v;
                        }
                    }
                    if its == 10 || its == 20 {
                        t += x;
                        for i in 0..=nn {
                            at!(i, i) -= x;
                        }
                        s = at!(nn, nn - 1).abs() + at!(nn - 1, nn - 2).abs();
                        x = 0.75 * s;
                        y = x;
                        w = -0.4375 * s * s;
                    }
                    its += 1;
                    let mut mm = nn - 2;
                    while mm >= l {
                        z = at!(mm, mm);
                        r = x - z;
                        s = y - z;
                        p = (r * s - w) / at!(mm + 1, mm) + at!(mm, mm + 1);
                        q = at!(mm + 1, mm + 1) - z - r - s;
                        r = at!(mm + 2, mm + 1);
                        s = p.abs() + q.abs() + r.abs();
                        p /= s;
                        q /= s;
                        r /= s;
                        if mm == l {
                            break;
                        }
                        let u = at!(mm, mm - 1).abs() * (q.abs() + r.abs());
                        let v = p.abs() * (at!(mm - 1, mm - 1).abs() + z.abs() + at!(mm + 1, mm + 1).abs());
                        if u + v == v {
                            break;
                        }
                        mm -= 1;
                    }
                    for i in mm + 2..=nn {
                        at!(i, i - 2) = 0.0;
                        if i != mm + 2 {
                            at!(i, i - 3) = 0.0;
                        }
                    }
                    let mut k = mm;
                    while k <= nn - 1 {
                        if k != mm {
                            p = at!(k, k - 1);
                            q = at!(k + 1, k - 1);
                            r = 0.0;
                            if k != nn - 1 {
                                r = at!(k + 2, k - 1);
                            }
                            x = p.abs() + q.abs() + r.abs();
                            if x != 0.0 {
                                p /= x;
                                q /= x;
                                r /= x;
                            }
                        }
                        s = sign((p * p + q * q + r * r).sqrt(), p);
                        if s != 0.0 {
                            if k == mm {
                                if l != mm {
                                    at!(k, k - 1) = -at!(k, k - 1);
                                }
                            } else {
                                at!(k, k - 1) = -s * x;
                            }
                            p += s;
                            x = p / s;
                            y = q / s;
                            z = r / s;
                            q /= p;
                            r /= p;
                            for j in k..=nn {
                                p = at!(k, j) + q * at!(k + 1, j);
                                if k != nn - 1 {
                                    p += r * at!(k + 2, j);
                                    at!(k + 2, j) -= p * z;
                                }
                                at!(k + 1, j) -= p * y;
                                at!(k, j) -= p * x;
                            }
                            let mmin = if nn < k + 3 { nn } else { k + 3 };
                            for i in l..=mmin {
                                p = x * at!(i, k) + y * at!(i, k + 1);
                                if k != nn - 1 {
                                    p += z * at!(i, k + 2);
                                    at!(i, k + 2) -= p * r;
                                }
                                at!(i, k + 1) -= p * q;
                                at!(i, k) -= p;
                            }
                        }
                        k += 1;
                    }
                }
            }
            if l >= nn - 1 {
                break;
            }
        }
    }
    if out.iter().any(|c| !c.re.is_finite() || !c.im.is_finite()) {
        return None;
    }
    Some(out)
}

/// Coefficients `[1, c_3, c_2, c_1, c_0]` of `det(λ I − h)` for a 4x4 `h`
/// (Faddeev–LeVerrier).
#[allow(clippy::needless_range_loop)]
fn charpoly4(h: &[[f64; 4]; 4]) -> [f64; 5] {
    let mut m = [[0.0f64; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let mut c = [1.0, 0.0, 0.0, 0.0, 0.0];
    for k in 1..=4 {
        // am = h m, c_k = -tr(am) / k, m = am + c_k I
        let mut am = [[0.0f64; 4]; 4];
        let mut tr = 0.0;
        for i in 0..4 {
            for j in 0..4 {
                let mut acc = 0.0;
                for (l, hrow) in h[i].iter().enumerate() {
                    acc += hrow * m[l][j];
                }
                am[i][j] = acc;
            }
            tr += am[i][i];
        }
        let ck = -tr / k as f64;
        c[k] = ck;
        if k < 4 {
            for (i, row) in am.iter_mut().enumerate() {
                row[i] += ck;
            }
            m = am;
        }
    }
    c
}

/// A real quadratic factor `λ² + u λ + v` of the monic quartic `c`
/// (`[1, a, b, c, d]`): Ferrari's factorisation through the largest root of
/// the resolvent cubic (closed form), polished by at most 4 Bairstow steps.
/// Only a shift hint for the QR iteration: `None` when the closed form
/// degenerates (e.g. a biquadratic quartic), then the ordinary shifts are used.
fn quadratic_factor(cf: &[f64; 5]) -> Option<(f64, f64)> {
    let (a, b, c, d) = (cf[1], cf[2], cf[3], cf[4]);
    // depressed quartic y^4 + p y^2 + q y + r, x = y - a/4
    let a2 = a * a;
    let p = b - 0.375 * a2;
    let q = c - 0.5 * a * b + 0.125 * a2 * a;
    let r = d - 0.25 * a * c + a2 * b / 16.0 - 3.0 * a2 * a2 / 256.0;
    // resolvent m^3 + p m^2 + (p^2/4 - r) m - q^2/8 = 0, largest real root
    let (ca, cb, cc) = (p, 0.25 * p * p - r, -0.125 * q * q);
    let qq = (ca * ca - 3.0 * cb) / 9.0;
    let rr = (2.0 * ca * ca * ca - 9.0 * ca * cb + 27.0 * cc) / 54.0;
    let m = if rr * rr < qq * qq * qq {
        let th = (rr / (qq * qq * qq).sqrt()).clamp(-1.0, 1.0).acos();
        -2.0 * qq.sqrt() * ((th + 2.0 * std::f64::consts::PI) / 3.0).cos() - ca / 3.0
    } else {
        let s = -rr.signum() * (rr.abs() + (rr * rr - qq * qq * qq).sqrt()).cbrt();
        let t = if s == 0.0 { 0.0 } else { qq / s };
        s + t - ca / 3.0
    };
    let sigma = (2.0 * m).sqrt();
    if !(sigma.is_finite() && sigma > 1e-8 * (p.abs().sqrt() + r.abs().sqrt().sqrt() + q.abs().cbrt())) {
        return None;
    }
    // y^2 + sigma y + k, k = p/2 + m - q/(2 sigma); back to x
    let k = 0.5 * p + m - q / (2.0 * sigma);
    let mut u = 0.5 * a + sigma;
    let mut v = a2 / 16.0 + 0.25 * sigma * a + k;
    if !(u.is_finite() && v.is_finite()) {
        return None;
    }
    // Bairstow polish: (x^2 + u x + v) divides the quartic
    for _ in 0..4 {
        let b0 = 1.0;
        let b1 = a - u;
        let b2 = b - u * b1 - v;
        let b3 = c - u * b2 - v * b1;
        let b4 = d - u * b3 - v * b2;
        let d0 = b0;
        let d1 = b1 - u * d0;
        let d2 = b2 - u * d1 - v * d0;
        let d3 = b3 - u * d2 - v * d1;
        let det = d2 * d2 - d1 * d3;
        if det == 0.0 || !det.is_finite() {
            break;
        }
        let du = (b3 * d2 - d1 * b4) / det;
        let dv = (d2 * b4 - d3 * b3) / det;
        if !(du.is_finite() && dv.is_finite()) || du.abs() > 0.1 * (u.abs() + v.abs().sqrt() + 1.0) {
            break;
        }
        u += du;
        v += dv;
        let sc = u.abs() + v.abs().sqrt();
        if du.abs() <= 1e-14 * sc && dv.abs() <= 1e-14 * sc * sc {
            break;
        }
    }
    Some((u, v))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Complex, SMatrix};

    fn sorted(v: &[Complex<f64>]) -> Vec<Complex<f64>> {
        let mut v = v.to_vec();
        v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        v
    }

    fn check<const N: usize>(m: SMatrix<f64, N, N>) {
        let ours = eigenvalues_hqr(&m).expect("converged");
        let dm = nalgebra::DMatrix::from_fn(N, N, |i, j| m[(i, j)]);
        let refe = nalgebra::Schur::try_new(dm, f64::EPSILON, 10_000).unwrap().complex_eigenvalues();
        let (a, b) = (sorted(ours.as_slice()), sorted(refe.as_slice()));
        let scale = m.amax().max(1.0);
        for (x, y) in a.iter().zip(b.iter()) {
            assert!((x - y).norm() <= 1e-10 * scale, "{m}: {a:?} vs {b:?}");
        }
        // trace and determinant
        let tr: f64 = a.iter().map(|c| c.re).sum();
        assert!((tr - m.trace()).abs() <= 1e-12 * scale * N as f64);
    }

    #[test]
    fn hqr_matches_nalgebra_schur() {
        let mut seed = 12345u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..200 {
            check(SMatrix::<f64, 4, 4>::from_fn(|_, _| rnd()));
            check(SMatrix::<f64, 7, 7>::from_fn(|_, _| rnd()));
            check(SMatrix::<f64, 2, 2>::from_fn(|_, _| rnd()));
            check(SMatrix::<f64, 1, 1>::from_fn(|_, _| rnd()));
        }
        // 4x4 with the characteristic-polynomial shifts: scaled, graded,
        // two complex pairs of very different size, near-repeated pairs
        for k in 0..200 {
            let scale = [1e-3, 1.0, 1e3, 37.0][k % 4];
            check(SMatrix::<f64, 4, 4>::from_fn(|_, _| rnd() * scale));
            let g = SMatrix::<f64, 4, 4>::from_fn(|i, j| rnd() * 10f64.powi(i as i32 - j as i32));
            check(g);
            let t = SMatrix::<f64, 4, 4>::from_fn(|_, _| rnd()) + SMatrix::<f64, 4, 4>::identity() * 3.0;
            let (w1, w2, re2) = (rnd(), 20.0 * rnd(), -12.0 + rnd());
            let eps = [0.0, 1e-8, 1e-4, 0.1][k % 4];
            let d = SMatrix::<f64, 4, 4>::new(-0.1, w1, 0.0, 0.0, -w1, -0.1, 0.0, 0.0, 0.0, 0.0, re2, w2, 0.0, 0.0, -w2 - eps, re2 + eps);
            if let Some(ti) = t.try_inverse() {
                check(t * d * ti);
            }
        }
        // rotation blocks, repeated and zero eigenvalues, triangular, sparse
        check(SMatrix::<f64, 4, 4>::new(0.0, -2.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0));
        check(SMatrix::<f64, 4, 4>::identity());
        check(SMatrix::<f64, 4, 4>::zeros());
        check(SMatrix::<f64, 4, 4>::new(1.0, 2.0, 3.0, 4.0, 0.0, 1.0, 5.0, 6.0, 0.0, 0.0, 1.0, 7.0, 0.0, 0.0, 0.0, 1.0));
        check(SMatrix::<f64, 3, 3>::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0));
    }
}
