//! Discretised PDE problems shared by the sparse tests and benchmarks.
#![allow(dead_code)]

use nalgebra::{allocator::Allocator, DVector, DefaultAllocator, Dyn, OVector};
use nanoswim::continuation::sparse::{SparseProblem, SparsityPattern};
use nanoswim::continuation::{DualScalar, Problem};

/// 2-D Bratu `Δu + λ eᵘ = 0` on the unit square, zero Dirichlet data,
/// 5-point differences on an `N × N` interior grid (`h = 1/(N+1)`).
pub struct Bratu2 {
    pub m: usize,
}
impl Problem for Bratu2 {
    type N = Dyn;
    fn dim(&self) -> Dyn {
        Dyn(self.m * self.m)
    }
    fn residual<D: DualScalar>(&self, u: &OVector<D, Dyn>, lam: D) -> OVector<D, Dyn>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        let m = self.m;
        let h2 = ((m + 1) as f64).powi(2);
        let zero = D::from(0.0);
        OVector::<D, Dyn>::from_fn(m * m, |k, _| {
            let (i, j) = (k % m, k / m);
            let w = if i > 0 { u[k - 1] } else { zero };
            let e = if i + 1 < m { u[k + 1] } else { zero };
            let s = if j > 0 { u[k - m] } else { zero };
            let n = if j + 1 < m { u[k + m] } else { zero };
            (w + e + s + n - u[k] * 4.0) * h2 + lam * u[k].exp()
        })
    }
}
impl SparseProblem for Bratu2 {
    fn jacobian_pattern(&self) -> Option<SparsityPattern> {
        let m = self.m;
        let mut e = Vec::new();
        for k in 0..m * m {
            let (i, j) = (k % m, k / m);
            e.push((k, k));
            if i > 0 {
                e.push((k, k - 1));
            }
            if i + 1 < m {
                e.push((k, k + 1));
            }
            if j > 0 {
                e.push((k, k - m));
            }
            if j + 1 < m {
                e.push((k, k + m));
            }
        }
        SparsityPattern::from_entries(m * m, e).ok()
    }
}

/// Brusselator `u_t = D_u u_xx + A − (B+1)u + u²v`, `v_t = D_v v_xx + Bu − u²v`
/// on `[0, L]`, Neumann, `n` cells (cell-centred, `h = L/n`, mirrored ghost
/// cells), unknowns interleaved `(u_0, v_0, u_1, v_1, ...)`, parameter `B`.
/// The discrete Laplacian has eigenvalues `−μ_k`, `μ_k = (4/h²) sin²(kπ/(2n))`.
pub struct Bruss {
    pub n: usize,
    pub a: f64,
    pub len: f64,
    pub du: f64,
    pub dv: f64,
}
impl Bruss {
    pub fn mu(&self, k: usize) -> f64 {
        let h = self.len / self.n as f64;
        4.0 / (h * h) * (k as f64 * std::f64::consts::PI / (2.0 * self.n as f64)).sin().powi(2)
    }
    pub fn state(&self, b: f64) -> DVector<f64> {
        DVector::from_fn(2 * self.n, |i, _| if i % 2 == 0 { self.a } else { b / self.a })
    }
}
impl Problem for Bruss {
    type N = Dyn;
    fn dim(&self) -> Dyn {
        Dyn(2 * self.n)
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Dyn>, b: D) -> OVector<D, Dyn>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        let n = self.n;
        let h = self.len / n as f64;
        let ih2 = 1.0 / (h * h);
        OVector::<D, Dyn>::from_fn(2 * n, |r, _| {
            let i = r / 2;
            let (l, rr) = (if i > 0 { i - 1 } else { i }, if i + 1 < n { i + 1 } else { i });
            let (u, v) = (x[2 * i], x[2 * i + 1]);
            if r % 2 == 0 {
                let lap = (x[2 * l] + x[2 * rr] - u * 2.0) * ih2;
                lap * self.du + self.a - (b + 1.0) * u + u * u * v
            } else {
                let lap = (x[2 * l + 1] + x[2 * rr + 1] - v * 2.0) * ih2;
                lap * self.dv + b * u - u * u * v
            }
        })
    }
}
impl SparseProblem for Bruss {} // pattern detected

/// `(u_{i−1} − 2u_i + u_{i+1})/h²` on `(0, 1)` with zero Dirichlet data,
/// `n = u.len()` interior points, `h = 1/(n+1)`.
fn second_difference<D: DualScalar>(u: &OVector<D, Dyn>, i: usize) -> D {
    let n = u.len();
    let h2 = ((n + 1) as f64).powi(2);
    let zero = D::from(0.0);
    let l = if i > 0 { u[i - 1] } else { zero };
    let r = if i + 1 < n { u[i + 1] } else { zero };
    (l - u[i] * 2.0 + r) * h2
}

/// 1-D Bratu `u'' + λ eᵘ = 0` on `(0, 1)`, zero Dirichlet data, `n`
/// interior points (`h = 1/(n+1)`), pattern detected (tridiagonal).
pub struct Bratu1 {
    pub n: usize,
}
impl Problem for Bratu1 {
    type N = Dyn;
    fn dim(&self) -> Dyn {
        Dyn(self.n)
    }
    fn residual<D: DualScalar>(&self, u: &OVector<D, Dyn>, lam: D) -> OVector<D, Dyn>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        OVector::<D, Dyn>::from_fn(self.n, |i, _| second_difference(u, i) + lam * u[i].exp())
    }
}
impl SparseProblem for Bratu1 {}

/// [`Bratu1`] with its tridiagonal pattern declared (no detection sweeps).
pub struct Bratu1Banded {
    pub n: usize,
}
impl Problem for Bratu1Banded {
    type N = Dyn;
    fn dim(&self) -> Dyn {
        Dyn(self.n)
    }
    fn residual<D: DualScalar>(&self, u: &OVector<D, Dyn>, lam: D) -> OVector<D, Dyn>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        Bratu1 { n: self.n }.residual(u, lam)
    }
}
impl SparseProblem for Bratu1Banded {
    fn jacobian_pattern(&self) -> Option<SparsityPattern> {
        SparsityPattern::banded(self.n, 1, 1).ok()
    }
}

/// The pitchfork problem `u'' + λu − u³ = 0` on `(0, 1)`, zero Dirichlet
/// data, `n` interior points (`h = 1/(n+1)`), tridiagonal pattern declared.
/// On the trivial branch `u = 0`, `f_x = L + λI` has the simple eigenvalues
/// `λ − μ_k`, `μ_k = (4/h²) sin²(kπh/2)`: a symmetric (`u → −u`) pitchfork
/// branch point at each `λ = μ_k`.
pub struct Pitchfork1 {
    pub n: usize,
}
impl Pitchfork1 {
    pub fn mu(&self, k: usize) -> f64 {
        let h = 1.0 / (self.n + 1) as f64;
        4.0 / (h * h) * (k as f64 * std::f64::consts::PI * h / 2.0).sin().powi(2)
    }
}
impl Problem for Pitchfork1 {
    type N = Dyn;
    fn dim(&self) -> Dyn {
        Dyn(self.n)
    }
    fn residual<D: DualScalar>(&self, u: &OVector<D, Dyn>, lam: D) -> OVector<D, Dyn>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        OVector::<D, Dyn>::from_fn(self.n, |i, _| second_difference(u, i) + lam * u[i] - u[i] * u[i] * u[i])
    }
}
impl SparseProblem for Pitchfork1 {
    fn jacobian_pattern(&self) -> Option<SparsityPattern> {
        SparsityPattern::banded(self.n, 1, 1).ok()
    }
}
