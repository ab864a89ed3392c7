//! Orthogonal collocation on Gauss–Legendre points: the basis, the discrete
//! orbit ([`Orbit`]) and the Newton system of the boundary-value problem.
//!
//! The orbit `u(τ)`, `τ ∈ [0, 1]`, solves `u' = T f(u, p)`, `u(1) = u(0) + ρ`
//! (`ρ` the rotation vector, zero for an ordinary cycle). On each mesh
//! interval `[τ_j, τ_{j+1}]` (length `h_j`) `u` is the polynomial of degree
//! `m = NCOL` through `m + 1` equidistant nodes; it satisfies the equation at
//! the `m` Gauss–Legendre points `z_{j,k}` of the interval.

use super::super::error::{ContinuationError, Result};
use super::super::problem::{DimAllocator, Problem};
use nalgebra::{DefaultAllocator, OVector, U1};

/// Gauss–Legendre nodes on `[0, 1]` and weights (summing to 1) of order `m`,
/// by Newton's iteration on the Legendre polynomial `P_m`.
pub(crate) fn gauss_legendre(m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut z = Vec::with_capacity(m);
    let mut w = Vec::with_capacity(m);
    for k in 0..m {
        let mut x = (std::f64::consts::PI * (k as f64 + 0.75) / (m as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // P_m(x) and P_m'(x) by the three-term recurrence.
            let (mut p0, mut p1) = (1.0, x);
            for l in 2..=m {
                let p2 = ((2 * l - 1) as f64 * x * p1 - (l - 1) as f64 * p0) / l as f64;
                p0 = p1;
                p1 = p2;
            }
            let pm = if m == 0 { 1.0 } else if m == 1 { x } else { p1 };
            let pm1 = if m == 1 { 1.0 } else { p0 };
            dp = m as f64 * (x * pm - pm1) / (x * x - 1.0);
            let dx = pm / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        z.push(0.5 * (1.0 - x));
        w.push(1.0 / ((1.0 - x * x) * dp * dp));
    }
    let mut idx: Vec<usize> = (0..m).collect();
    idx.sort_by(|&a, &b| z[a].total_cmp(&z[b]));
    (idx.iter().map(|&i| z[i]).collect(), idx.iter().map(|&i| w[i]).collect())
}

/// Lagrange basis on the equidistant nodes `i/m`, `i = 0..=m`: values and
/// derivatives at `x`.
pub(crate) fn lagrange(m: usize, x: f64) -> (Vec<f64>, Vec<f64>) {
    let nodes: Vec<f64> = (0..=m).map(|i| i as f64 / m as f64).collect();
    let mut l = vec![0.0; m + 1];
    let mut dl = vec![0.0; m + 1];
    for i in 0..=m {
        let mut den = 1.0;
        for j in 0..=m {
            if j != i {
                den *= nodes[i] - nodes[j];
            }
        }
        let mut num = 1.0;
        for j in 0..=m {
            if j != i {
                num *= x - nodes[j];
            }
        }
        l[i] = num / den;
        let mut d = 0.0;
        for k in 0..=m {
            if k == i {
                continue;
            }
            let mut prod = 1.0;
            for j in 0..=m {
                if j != i && j != k {
                    prod *= x - nodes[j];
                }
            }
            d += prod;
        }
        dl[i] = d / den;
    }
    (l, dl)
}

/// The collocation scheme of one `NCOL`: Gauss points, weights, basis tables.
#[derive(Clone, Debug)]
pub(crate) struct Scheme {
    pub m: usize,

    pub gw: Vec<f64>,
    /// `lag[k][i] = l_i(z_k)`.
    pub lag: Vec<Vec<f64>>,
    /// `dlag[k][i] = l_i'(z_k)` (local coordinate in `[0, 1]`).
    pub dlag: Vec<Vec<f64>>,
}

impl Scheme {
    pub fn new(m: usize) -> Self {
        let (z, gw) = gauss_legendre(m);
        let (lag, dlag) = z.iter().map(|&x| lagrange(m, x)).unzip();
        Scheme { m, gw, lag, dlag }
    }
}

/// A periodic orbit (or rotation) discretised by collocation.
///
/// `u(τ)` on `τ ∈ [0, 1]`, time `t = T τ`; `u(1) = u(0) + rotation`. The
/// node values are stored interval by interval: node `(j, i)`, `i = 0..NCOL`,
/// at `τ_j + i h_j / NCOL`, flat index `(j NCOL + i) n` (the node `(NTST, 0)`
/// is `u(0) + rotation` and not stored).
#[derive(Clone, Debug, PartialEq)]
pub struct Orbit {
    /// State dimension `n`.
    pub n: usize,
    /// Number of mesh intervals `NTST`.
    pub ntst: usize,
    /// Collocation points per interval `NCOL` (polynomial degree).
    pub ncol: usize,
    /// Mesh `0 = τ_0 < τ_1 < … < τ_NTST = 1`.
    pub mesh: Vec<f64>,
    /// Node values, `n · NTST · NCOL` numbers.
    pub u: Vec<f64>,
    /// Period `T` (time units of the vector field).
    pub period: f64,
    /// Parameter `p`.
    pub p: f64,
    /// `u(1) − u(0)`: `2π k` in the angular components of a rotation, else 0.
    pub rotation: Vec<f64>,
}

impl Orbit {
    /// Number of stored nodes `NTST · NCOL`.
    pub fn nodes(&self) -> usize {
        self.ntst * self.ncol
    }

    /// The state at node `(j, i)` (`i` may be `NCOL`, the next interval's first node).
    pub fn node(&self, j: usize, i: usize) -> Vec<f64> {
        let idx = j * self.ncol + i;
        if idx >= self.nodes() {
            let k = idx - self.nodes();
            (0..self.n).map(|a| self.u[k * self.n + a] + self.rotation[a]).collect()
        } else {
            self.u[idx * self.n..(idx + 1) * self.n].to_vec()
        }
    }

    /// Mesh position `τ` of node `(j, i)`.
    pub fn node_tau(&self, j: usize, i: usize) -> f64 {
        self.mesh[j] + (self.mesh[j + 1] - self.mesh[j]) * i as f64 / self.ncol as f64
    }

    /// `u(τ)` for `τ ∈ [0, 1]` (the collocation polynomial; values outside are
    /// reduced modulo 1, adding the rotation per turn).
    pub fn eval(&self, tau: f64) -> Vec<f64> {
        let turns = tau.floor();
        let t = tau - turns;
        let j = match self.mesh.binary_search_by(|m| m.total_cmp(&t)) {
            Ok(j) => j.min(self.ntst - 1),
            Err(j) => j.saturating_sub(1).min(self.ntst - 1),
        };
        let h = self.mesh[j + 1] - self.mesh[j];
        let (l, _) = lagrange(self.ncol, (t - self.mesh[j]) / h);
        let mut x = vec![0.0; self.n];
        for (i, li) in l.iter().enumerate() {
            let v = self.node(j, i);
            for a in 0..self.n {
                x[a] += li * v[a];
            }
        }
        for a in 0..self.n {
            x[a] += turns * self.rotation[a];
        }
        x
    }

    /// Mean `(1/T) ∫₀ᵀ g(x(t)) dt` of an observable, by the Gauss quadrature
    /// of the collocation points (exact for the collocation polynomial to
    /// order `2 NCOL`).
    pub fn mean(&self, mut g: impl FnMut(&[f64]) -> f64) -> f64 {
        let s = Scheme::new(self.ncol);
        let mut acc = 0.0;
        let mut x = vec![0.0; self.n];
        for j in 0..self.ntst {
            let h = self.mesh[j + 1] - self.mesh[j];
            for k in 0..self.ncol {
                x.iter_mut().for_each(|v| *v = 0.0);
                for i in 0..=self.ncol {
                    let v = self.node(j, i);
                    for a in 0..self.n {
                        x[a] += s.lag[k][i] * v[a];
                    }
                }
                acc += h * s.gw[k] * g(&x);
            }
        }
        acc
    }

    /// `(min, max)` of component `a` over the nodes.
    pub fn range(&self, a: usize) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for j in 0..self.ntst {
            for i in 0..self.ncol {
                let v = self.u[(j * self.ncol + i) * self.n + a];
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        (lo, hi)
    }

    /// `(t, x(t))` at every node (and the closing node at `t = T`).
    pub fn time_series(&self) -> Vec<(f64, Vec<f64>)> {
        let mut out = Vec::with_capacity(self.nodes() + 1);
        for j in 0..self.ntst {
            for i in 0..self.ncol {
                out.push((self.period * self.node_tau(j, i), self.node(j, i)));
            }
        }
        out.push((self.period, self.node(self.ntst, 0)));
        out
    }

    /// The same orbit on a new mesh (same `NCOL`), by evaluating the
    /// collocation polynomials at the new nodes.
    pub fn remesh(&self, mesh: &[f64]) -> Orbit {
        let ntst = mesh.len() - 1;
        let mut u = Vec::with_capacity(self.n * ntst * self.ncol);
        for j in 0..ntst {
            for i in 0..self.ncol {
                let t = mesh[j] + (mesh[j + 1] - mesh[j]) * i as f64 / self.ncol as f64;
                u.extend(self.eval(t));
            }
        }
        Orbit { ntst, mesh: mesh.to_vec(), u, ..self.clone() }
    }

    /// `true` if every number is finite.
    pub fn is_finite(&self) -> bool {
        self.period.is_finite() && self.p.is_finite() && self.u.iter().all(|v| v.is_finite())
    }
}

/// Unknown vector `X = (u nodes, T, p)` of an orbit.
pub(crate) fn pack(o: &Orbit) -> Vec<f64> {
    let mut x = o.u.clone();
    x.push(o.period);
    x.push(o.p);
    x
}

pub(crate) fn unpack(template: &Orbit, x: &[f64]) -> Orbit {
    let nu = template.u.len();
    Orbit { u: x[..nu].to_vec(), period: x[nu], p: x[nu + 1], ..template.clone() }
}

/// Data of the previous orbit for the integral phase condition
/// `∫₀¹ ⟨u − u_old, u_old'⟩ dτ = 0`: `u_old` and `u_old'` at the collocation points.
#[derive(Clone, Debug)]
pub(crate) struct PhaseRef {
    pub x: Vec<f64>,
    pub dx: Vec<f64>,
}

/// Values and `τ`-derivatives of the collocation polynomials at every collocation point.
pub(crate) fn at_collocation(o: &Orbit, s: &Scheme) -> (Vec<f64>, Vec<f64>) {
    let n = o.n;
    let np = o.ntst * s.m;
    let mut x = vec![0.0; n * np];
    let mut dx = vec![0.0; n * np];
    for j in 0..o.ntst {
        let h = o.mesh[j + 1] - o.mesh[j];
        for i in 0..=s.m {
            let v = o.node(j, i);
            for k in 0..s.m {
                let r = (j * s.m + k) * n;
                for a in 0..n {
                    x[r + a] += s.lag[k][i] * v[a];
                    dx[r + a] += s.dlag[k][i] / h * v[a];
                }
            }
        }
    }
    (x, dx)
}

impl PhaseRef {
    pub fn new(o: &Orbit, s: &Scheme) -> Self {
        let (x, dx) = at_collocation(o, s);
        PhaseRef { x, dx }
    }
}

/// The last row of the Newton system.
pub(crate) enum LastRow<'a> {
    /// Pseudo-arclength `⟨X − X_pred, t₀⟩_W = 0`, `W` the diagonal weights.
    Arclength { pred: &'a [f64], tangent: &'a [f64], weights: &'a [f64] },
    /// Fixed parameter `p = p_fixed`.
    FixedP(f64),
}

/// `T f_x` at every collocation point (row-major `n × n` blocks, point
/// `(j, k)` at `(j NCOL + k) n²`): the discrete variational equation.
pub(crate) fn tfx_at<P: Problem>(problem: &P, o: &Orbit, s: &Scheme) -> Result<Vec<f64>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let n = o.n;
    let nd = problem.dim();
    let (x, _) = at_collocation(o, s);
    let mut tfx = vec![0.0; x.len() * n];
    for (p, xp) in x.chunks_exact(n).enumerate() {
        let xo = OVector::<f64, P::N>::from_iterator_generic(nd, U1, xp.iter().copied());
        let lin = problem.linearize(&xo, o.p);
        if !lin.is_finite() {
            return Err(ContinuationError::NonFinite { context: "vector field on the orbit" });
        }
        for a in 0..n {
            for b in 0..n {
                tfx[(p * n + a) * n + b] = o.period * lin.fx[(a, b)];
            }
        }
    }
    Ok(tfx)
}

/// Uniform mesh of `ntst` intervals.
pub(crate) fn uniform_mesh(ntst: usize) -> Vec<f64> {
    (0..=ntst).map(|j| j as f64 / ntst as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_degree_2m_minus_1_exactly() {
        for m in 1..=7 {
            let (z, w) = gauss_legendre(m);
            let deg = 2 * m - 1;
            let q: f64 = z.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
            assert!((q - 1.0 / (deg as f64 + 1.0)).abs() < 1e-14, "m {m}: {q}");
        }
    }

    #[test]
    fn lagrange_derivative_of_a_cubic_is_exact() {
        let m = 4;
        let (_, dl) = lagrange(m, 0.3);
        let d: f64 = (0..=m).map(|i| dl[i] * (i as f64 / m as f64).powi(3)).sum();
        assert!((d - 3.0 * 0.09).abs() < 1e-13);
    }
}
