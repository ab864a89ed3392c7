//! Matrix-free mode: Jacobian–vector products from one `Dual64` sweep, the
//! bordered linear systems by restarted GMRES with a user preconditioner.

use super::lu::ShiftedLu;
use super::pattern::{jacobian_vector_product, linearize_coloured, Colouring, SparsityPattern};
use super::SparseProblem;
use crate::continuation::error::{ContinuationError, Result};
use crate::continuation::problem::Problem;
use crate::continuation::solver::{dense_contracted_hessian, BorderedSolver};
use nalgebra::{DVector, Dyn};
use std::cell::Cell;

/// Settings of restarted GMRES (a plain struct with `Default` and
/// [`GmresSettings::validate`]).
#[derive(Clone, Debug, PartialEq)]
pub struct GmresSettings {
    /// Krylov dimension before a restart, `≥ 1` (default 40).
    pub restart: usize,
    /// Relative tolerance `‖r − M z‖₂ ≤ tol ‖r‖₂`, in `(0, 1)` (default 1e-10).
    pub tol: f64,
    /// Total matrix–vector products allowed per solve, `≥ 1` (default 400).
    pub max_iter: usize,
    /// The preconditioner is rebuilt (at the point of the next
    /// factorisation) once a solve needed more than this many products
    /// (default 10; 0: rebuild at every factorisation).
    pub rebuild_above: usize,
}

impl Default for GmresSettings {
    fn default() -> Self {
        GmresSettings { restart: 40, tol: 1e-10, max_iter: 400, rebuild_above: 10 }
    }
}

impl GmresSettings {
    /// Check every field; the first violation as [`ContinuationError::InvalidSettings`].
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &'static str, reason: &str| Err(ContinuationError::InvalidSettings { field, reason: reason.into() });
        if self.restart == 0 {
            return bad("gmres.restart", "must be >= 1");
        }
        if !(self.tol > 0.0 && self.tol < 1.0) {
            return bad("gmres.tol", "must lie in (0, 1)");
        }
        if self.max_iter == 0 {
            return bad("gmres.max_iter", "must be >= 1");
        }
        Ok(())
    }
}

/// Result of [`gmres`].
#[derive(Clone, Debug, PartialEq)]
pub struct GmresOutcome {
    /// The approximate solution `z`.
    pub z: Vec<f64>,
    /// Matrix–vector products used.
    pub iterations: usize,
    /// True relative residual `‖r − A z‖₂ / ‖r‖₂` (recomputed, not the
    /// Givens estimate).
    pub relative_residual: f64,
    /// `relative_residual ≤ tol`.
    pub converged: bool,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Restarted GMRES(m) for `A z = r` with right preconditioning
/// (`A M⁻¹ u = r`, `z = M⁻¹ u`, so the residual minimised is the true one):
/// Arnoldi with modified Gram–Schmidt, the Hessenberg least-squares problem
/// by Givens rotations, restarts after `s.restart` products from the true
/// residual. `apply_a(v, out)` sets `out = A v`, `apply_m(v, out)` sets
/// `out ≈ M⁻¹ v`. Errors: a non-finite product ([`ContinuationError::NonFinite`]).
pub fn gmres(
    mut apply_a: impl FnMut(&[f64], &mut [f64]) -> Result<()>,
    mut apply_m: impl FnMut(&[f64], &mut [f64]) -> Result<()>,
    r: &[f64],
    s: &GmresSettings,
) -> Result<GmresOutcome> {
    let n = r.len();
    let rnorm = norm(r);
    let mut z = vec![0.0; n];
    if rnorm == 0.0 {
        return Ok(GmresOutcome { z, iterations: 0, relative_residual: 0.0, converged: true });
    }
    if !rnorm.is_finite() {
        return Err(ContinuationError::NonFinite { context: "GMRES right-hand side" });
    }
    let target = s.tol * rnorm;
    let m = s.restart.min(n.max(1));
    let mut res = r.to_vec();
    let mut tmp = vec![0.0; n];
    let mut w = vec![0.0; n];
    let mut iterations = 0;
    loop {
        let beta = norm(&res);
        if beta <= target || iterations >= s.max_iter {
            let rel = beta / rnorm;
            return Ok(GmresOutcome { z, iterations, relative_residual: rel, converged: beta <= target });
        }
        let mut v: Vec<Vec<f64>> = vec![res.iter().map(|x| x / beta).collect()];
        let mut h: Vec<Vec<f64>> = Vec::new(); // columns, length j + 2
        let (mut cs, mut sn): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
        let mut g = vec![beta];
        for j in 0..m {
            apply_m(&v[j], &mut tmp)?;
            apply_a(&tmp, &mut w)?;
            iterations += 1;
            if w.iter().any(|x| !x.is_finite()) {
                return Err(ContinuationError::NonFinite { context: "GMRES matrix-vector product" });
            }
            let mut col = vec![0.0; j + 2];
            for (i, vi) in v.iter().enumerate() {
                let hij = dot(&w, vi);
                col[i] = hij;
                w.iter_mut().zip(vi).for_each(|(a, b)| *a -= hij * b);
            }
            let hn = norm(&w);
            col[j + 1] = hn;
            for i in 0..j {
                let (a, b) = (col[i], col[i + 1]);
                col[i] = cs[i] * a + sn[i] * b;
                col[i + 1] = -sn[i] * a + cs[i] * b;
            }
            let den = col[j].hypot(col[j + 1]);
            let (c, sv) = if den == 0.0 { (1.0, 0.0) } else { (col[j] / den, col[j + 1] / den) };
            col[j] = den;
            col[j + 1] = 0.0;
            cs.push(c);
            sn.push(sv);
            g.push(-sv * g[j]);
            g[j] *= c;
            h.push(col);
            let done = g[j + 1].abs() <= target || iterations >= s.max_iter || hn == 0.0;
            if !done {
                v.push(w.iter().map(|x| x / hn).collect());
            }
            if done {
                break;
            }
        }
        // y = H⁻¹ g (upper triangular k × k), z += M⁻¹ (V y)
        let k = h.len();
        let mut y = vec![0.0; k];
        for i in (0..k).rev() {
            let sum: f64 = ((i + 1)..k).map(|l| h[l][i] * y[l]).sum();
            y[i] = if h[i][i] != 0.0 { (g[i] - sum) / h[i][i] } else { 0.0 };
        }
        let mut u = vec![0.0; n];
        for (yi, vi) in y.iter().zip(&v) {
            u.iter_mut().zip(vi).for_each(|(a, b)| *a += yi * b);
        }
        apply_m(&u, &mut tmp)?;
        z.iter_mut().zip(&tmp).for_each(|(a, b)| *a += b);
        apply_a(&z, &mut w)?;
        res.iter_mut().zip(r.iter().zip(&w)).for_each(|(a, (b, c))| *a = b - c);
    }
}

/// A preconditioner of the matrix-free mode: `apply` returns `z ≈ f_x⁻¹ r`
/// for the Jacobian `f_x` of the problem `P` at the point of the last
/// [`Preconditioner::rebuild`]. The bordered system `[[f_x, b], [cᵀ, d]]` is
/// preconditioned from it by block elimination (the bordering lemma).
pub trait Preconditioner<P: Problem<N = Dyn>> {
    /// `z ≈ f_x⁻¹ r`.
    fn apply(&self, r: &DVector<f64>) -> DVector<f64>;

    /// Rebuild at `(x, p)` (called by the solver when the last GMRES solve
    /// needed more than [`GmresSettings::rebuild_above`] products). Default: nothing.
    fn rebuild(&mut self, _problem: &P, _x: &DVector<f64>, _p: f64) -> Result<()> {
        Ok(())
    }
}

/// `z = r` (plain GMRES).
#[derive(Clone, Copy, Debug, Default)]
pub struct IdentityPreconditioner;

impl<P: Problem<N = Dyn>> Preconditioner<P> for IdentityPreconditioner {
    fn apply(&self, r: &DVector<f64>) -> DVector<f64> {
        r.clone()
    }
}

/// `z = f_x(x₀, p₀)⁻¹ r` by the sparse LU of the coloured Jacobian at the
/// point `(x₀, p₀)` of the last rebuild (pattern declared by the problem or
/// detected at the first rebuild; symbolic factorisation reused).
#[derive(Default)]
pub struct SparseLuPreconditioner {
    pattern: Option<(SparsityPattern, Colouring)>,
    lu: Option<ShiftedLu>,
    factored: bool,
}

impl SparseLuPreconditioner {
    /// Not yet built (the identity until the first rebuild).
    pub fn new() -> Self {
        Self::default()
    }
}

impl<P: SparseProblem> Preconditioner<P> for SparseLuPreconditioner {
    fn apply(&self, r: &DVector<f64>) -> DVector<f64> {
        let mut z = r.clone();
        match &self.lu {
            Some(lu) if self.factored && lu.solve_in_place(z.as_mut_slice()).is_ok() => z,
            _ => r.clone(),
        }
    }

    /// Errors: a singular `f_x` at `(x, p)` (then `apply` is the identity
    /// until the next rebuild).
    fn rebuild(&mut self, problem: &P, x: &DVector<f64>, p: f64) -> Result<()> {
        if self.pattern.is_none() {
            let pt = match problem.jacobian_pattern() {
                Some(pt) => pt,
                None => SparsityPattern::detect(problem, x, p)?,
            };
            self.lu = Some(ShiftedLu::new(&pt)?);
            let col = pt.colouring();
            self.pattern = Some((pt, col));
        }
        let (pt, col) = self.pattern.as_ref().expect("set above");
        let lin = linearize_coloured(problem, pt, col, x, p);
        let lu = self.lu.as_mut().expect("set with the pattern");
        self.factored = false;
        lu.factor(&lin.fx, 0.0)?;
        self.factored = true;
        Ok(())
    }
}

/// `f` and `f_p` at a point of the matrix-free mode (no `f_x`).
#[derive(Clone, Debug)]
pub(crate) struct FreeLinearization {
    pub(crate) x: DVector<f64>,
    pub(crate) p: f64,
    pub(crate) f: DVector<f64>,
    pub(crate) fp: DVector<f64>,
    /// `max(‖f_x 1‖_∞, ‖f_x s‖_∞)`, `s = (±1)` alternating: a lower estimate
    /// of `‖f_x‖_∞` from two products.
    pub(crate) fx_scale: f64,
}

/// The factored state: the point of `f_x`, the border, `M̃⁻¹` data.
struct Bordered {
    x: DVector<f64>,
    p: f64,
    b: DVector<f64>,
    c: DVector<f64>,
    d: f64,
    /// `P b` (`P ≈ f_x⁻¹` the preconditioner).
    pb: DVector<f64>,
    /// `d − cᵀ P b`.
    schur: f64,
}

/// The matrix-free [`BorderedSolver`]: `M v` from one `Dual64` sweep of the
/// problem it is bound to, `M⁻¹ r` by [`gmres`] preconditioned by the block
/// elimination of `[[P⁻¹, b], [cᵀ, d]]`. Transposed solves are not
/// available (they need `f_xᵀ`, i.e. reverse mode).
pub(crate) struct MatrixFreeSolver<'a, P: Problem<N = Dyn>> {
    problem: &'a P,
    precond: Box<dyn Preconditioner<P> + 'a>,
    settings: GmresSettings,
    state: Option<Bordered>,
    built: bool,
    last_iterations: Cell<usize>,
    /// Number of factorisations so far.
    pub(crate) count: u64,
}

impl<'a, P: Problem<N = Dyn>> MatrixFreeSolver<'a, P> {
    pub(crate) fn new(problem: &'a P, precond: Box<dyn Preconditioner<P> + 'a>, settings: GmresSettings) -> Self {
        MatrixFreeSolver { problem, precond, settings, state: None, built: false, last_iterations: Cell::new(0), count: 0 }
    }

    fn set_border(&mut self, c: &DVector<f64>, d: f64) {
        if let Some(st) = self.state.as_mut() {
            st.c = c.clone();
            st.d = d;
            st.schur = d - c.dot(&st.pb);
        }
    }
}

impl<P: Problem<N = Dyn>> BorderedSolver<Dyn> for MatrixFreeSolver<'_, P> {
    type Lin = FreeLinearization;

    /// `f`, `f_p` from one sweep in `p`, and two `f_x v` products for the scale.
    fn linearize<Q: Problem<N = Dyn>>(&self, _problem: &Q, x: &DVector<f64>, p: f64) -> FreeLinearization {
        let n = x.nrows();
        let (f, fp) = jacobian_vector_product(self.problem, x, p, &DVector::zeros(n), 1.0);
        let ones = DVector::from_element(n, 1.0);
        let alt = DVector::from_fn(n, |i, _| if i % 2 == 0 { 1.0 } else { -1.0 });
        let s1 = jacobian_vector_product(self.problem, x, p, &ones, 0.0).1.amax();
        let s2 = jacobian_vector_product(self.problem, x, p, &alt, 0.0).1.amax();
        FreeLinearization { x: x.clone(), p, f, fp, fx_scale: s1.max(s2) }
    }

    fn f(lin: &FreeLinearization) -> &DVector<f64> {
        &lin.f
    }

    fn fp(lin: &FreeLinearization) -> &DVector<f64> {
        &lin.fp
    }

    fn is_finite(lin: &FreeLinearization) -> bool {
        lin.f.iter().chain(lin.fp.iter()).all(|v| v.is_finite()) && lin.fx_scale.is_finite()
    }

    fn fx_norm_inf(&self, lin: &FreeLinearization) -> f64 {
        lin.fx_scale
    }

    /// Stores the point and the border; rebuilds the preconditioner there if
    /// the last solve needed more than `rebuild_above` products (or it was
    /// never built).
    fn factor(&mut self, lin: &FreeLinearization, b: &DVector<f64>, c: &DVector<f64>, d: f64, _null: (&DVector<f64>, f64), _context: &'static str) -> Result<()> {
        if !self.built || self.last_iterations.get() > self.settings.rebuild_above {
            self.precond.rebuild(self.problem, &lin.x, lin.p)?;
            self.built = true;
            self.last_iterations.set(0);
        }
        let pb = self.precond.apply(b);
        self.state = Some(Bordered { x: lin.x.clone(), p: lin.p, b: b.clone(), c: c.clone(), d, pb, schur: 0.0 });
        self.set_border(c, d);
        self.count += 1;
        Ok(())
    }

    fn reborder(&mut self, c: &DVector<f64>, d: f64) -> Result<bool> {
        if self.state.is_none() {
            return Ok(false);
        }
        self.set_border(c, d);
        Ok(true)
    }

    fn solve(&self, rx: &DVector<f64>, rp: f64) -> Result<(DVector<f64>, f64)> {
        let st = self.state.as_ref().ok_or(ContinuationError::SingularJacobian { context: "matrix-free bordered system not set up" })?;
        let n = rx.nrows();
        let mut rhs = rx.as_slice().to_vec();
        rhs.push(rp);
        let apply_a = |v: &[f64], out: &mut [f64]| {
            let vx = DVector::from_column_slice(&v[..n]);
            let (_, jv) = jacobian_vector_product(self.problem, &st.x, st.p, &vx, 0.0);
            for i in 0..n {
                out[i] = jv[i] + st.b[i] * v[n];
            }
            out[n] = st.c.dot(&vx) + st.d * v[n];
            Ok(())
        };
        let apply_m = |v: &[f64], out: &mut [f64]| {
            let y = self.precond.apply(&DVector::from_column_slice(&v[..n]));
            let big = st.d.abs() + st.c.amax() * st.pb.amax();
            let zp = if st.schur.abs() > 1e-14 * big { (v[n] - st.c.dot(&y)) / st.schur } else { v[n] };
            for i in 0..n {
                out[i] = y[i] - st.pb[i] * zp;
            }
            out[n] = zp;
            Ok(())
        };
        let out = gmres(apply_a, apply_m, &rhs, &self.settings)?;
        self.last_iterations.set(out.iterations);
        if !out.converged {
            return Err(ContinuationError::SingularJacobian { context: "matrix-free bordered system: GMRES did not reach its tolerance" });
        }
        Ok((DVector::from_column_slice(&out.z[..n]), out.z[n]))
    }

    /// Not available matrix-free (needs `f_xᵀ`).
    fn solve_transpose(&self, _rx: &DVector<f64>, _rp: f64) -> Result<(DVector<f64>, f64)> {
        Err(ContinuationError::SingularJacobian { context: "matrix-free mode has no transposed solves (they need f_x^T)" })
    }

    /// `n + 1` hyper-dual sweeps (no pattern in this mode).
    fn contracted_hessian<Q: Problem<N = Dyn>>(&self, problem: &Q, x: &DVector<f64>, p: f64, w: &DVector<f64>, v: (&DVector<f64>, f64)) -> (DVector<f64>, f64) {
        dense_contracted_hessian(problem, x, p, w, v)
    }
}
