//! Small dense linear algebra used by the engine: an LU factorisation with
//! partial pivoting that also reports `sign(det)` and `ln|det|` (needed by the
//! branch-point test function), the weighted inner product, and the bordered
//! (extended) Jacobian.

use super::derivatives::Linearization;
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
    log_abs_det: f64,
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
        for v in a.iter() {
            if !v.is_finite() {
                return Err(ContinuationError::NonFinite { context });
            }
            scale = scale.max(v.abs());
        }
        let threshold = 4.0 * (n as f64) * f64::EPSILON * scale;
        let (rows, _) = a.shape_generic();
        let mut perm = OVector::<usize, D>::from_iterator_generic(rows, U1, 0..n);
        let mut sign = 1.0;
        let mut log_abs_det = 0.0;
        if scale == 0.0 {
            return Err(ContinuationError::SingularJacobian { context });
        }
        for k in 0..n {
            let mut piv = k;
            let mut best = a[(k, k)].abs();
            for i in k + 1..n {
                let v = a[(i, k)].abs();
                if v > best {
                    best = v;
                    piv = i;
                }
            }
            if best <= threshold {
                return Err(ContinuationError::SingularJacobian { context });
            }
            if piv != k {
                a.swap_rows(piv, k);
                perm.swap_rows(piv, k);
                sign = -sign;
            }
            let pivot = a[(k, k)];
            if pivot < 0.0 {
                sign = -sign;
            }
            log_abs_det += pivot.abs().ln();
            let inv = 1.0 / pivot;
            for i in k + 1..n {
                a[(i, k)] *= inv;
            }
            for j in k + 1..n {
                let akj = a[(k, j)];
                if akj != 0.0 {
                    for i in k + 1..n {
                        let lik = a[(i, k)];
                        a[(i, j)] -= lik * akj;
                    }
                }
            }
        }
        Ok(Lu { lu: a, perm, sign, log_abs_det })
    }

    /// Solve `A y = b`.
    pub fn solve(&self, b: &OVector<f64, D>) -> OVector<f64, D> {
        let n = self.lu.nrows();
        let mut y = b.clone();
        for i in 0..n {
            y[i] = b[self.perm[i]];
        }
        for j in 0..n {
            let yj = y[j];
            if yj != 0.0 {
                for i in j + 1..n {
                    y[i] -= self.lu[(i, j)] * yj;
                }
            }
        }
        for j in (0..n).rev() {
            y[j] /= self.lu[(j, j)];
            let yj = y[j];
            if yj != 0.0 {
                for i in 0..j {
                    y[i] -= self.lu[(i, j)] * yj;
                }
            }
        }
        y
    }

    /// `sign(det A)` (±1).
    pub fn det_sign(&self) -> f64 {
        self.sign
    }

    /// `ln |det A|`.
    pub fn log_abs_det(&self) -> f64 {
        self.log_abs_det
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

/// The bordered Jacobian `[[f_x, f_p], [c_xᵀ, c_p]]` of size `n + 1`.
pub(crate) fn bordered<N: StateDim>(
    lin: &Linearization<N>,
    cx: &OVector<f64, N>,
    cp: f64,
) -> OMatrix<f64, N::Ext, N::Ext>
where
    DefaultAllocator: DimAllocator<N>,
{
    let (nd, _) = lin.fx.shape_generic();
    let ext = nd.extended();
    let n = nd.value();
    let mut m = OMatrix::<f64, N::Ext, N::Ext>::zeros_generic(ext, ext);
    for j in 0..n {
        for i in 0..n {
            m[(i, j)] = lin.fx[(i, j)];
        }
        m[(n, j)] = cx[j];
    }
    for i in 0..n {
        m[(i, n)] = lin.fp[i];
    }
    m[(n, n)] = cp;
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
