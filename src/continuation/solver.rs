//! The linear algebra behind the Newton correctors and the fold refinement:
//! a linearisation of `f` and factorisations of bordered matrices
//!
//! ```text
//! M = [ f_x  b ]      (size n + 1),
//!     [ cᵀ   d ]
//! ```
//!
//! with solves by `M` and `Mᵀ`. One corrector ([`super::newton`]) and one fold
//! solver ([`super::fold`]) run on any implementation: [`DenseSolver`] (dense
//! `f_x`, dense LU of `M`) for the engine, and the sparse solver of
//! [`super::sparse`] (coloured Jacobian, sparse LU of `M` with a cached
//! symbolic factorisation).

use super::derivatives::{linearize, second_derivative, Linearization};
use super::error::Result;
use super::linalg::{border, extend, split_ext, Lu};
use super::problem::{DimAllocator, Problem, StateDim};
use nalgebra::{DefaultAllocator, OVector, U1};

/// Linear algebra of a bordered Newton iteration on `f(x, p) = 0`.
pub(crate) trait BorderedSolver<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// `f`, `f_x`, `f_p` at one point.
    type Lin: Clone;

    /// The linearisation at `(x, p)`.
    fn linearize<P: Problem<N = N>>(&self, problem: &P, x: &OVector<f64, N>, p: f64) -> Self::Lin;

    /// `f(x, p)` of a linearisation.
    fn f(lin: &Self::Lin) -> &OVector<f64, N>;

    /// `f_p(x, p)` of a linearisation.
    fn fp(lin: &Self::Lin) -> &OVector<f64, N>;

    /// `true` if `f`, `f_x`, `f_p` are all finite.
    fn is_finite(lin: &Self::Lin) -> bool;

    /// `‖f_x‖_∞` (largest absolute row sum).
    fn fx_norm_inf(&self, lin: &Self::Lin) -> f64;

    /// Factor `M = [[f_x, b], [cᵀ, d]]`. `null` is an approximate null vector
    /// of `[f_x, b]` (the tangent, or the null vector at a fold): a sparse
    /// factorisation uses its largest component to keep the sparse part
    /// regular. Errors: non-finite entries, a (numerically) singular `M`.
    fn factor(
        &mut self,
        lin: &Self::Lin,
        b: &OVector<f64, N>,
        c: &OVector<f64, N>,
        d: f64,
        null: (&OVector<f64, N>, f64),
        context: &'static str,
    ) -> Result<()>;

    /// Replace the last row of the factored `M` by `(cᵀ, d)`, keeping its
    /// `f_x` and `b`, without a new factorisation: `Ok(true)` if done,
    /// `Ok(false)` if this solver cannot (then the caller factors afresh).
    fn reborder(&mut self, _c: &OVector<f64, N>, _d: f64) -> Result<bool> {
        Ok(false)
    }

    /// `M⁻¹ (r_x, r_p)` with the last factorisation.
    fn solve(&self, rx: &OVector<f64, N>, rp: f64) -> Result<(OVector<f64, N>, f64)>;

    /// `M⁻ᵀ (r_x, r_p)` with the last factorisation.
    fn solve_transpose(&self, rx: &OVector<f64, N>, rp: f64) -> Result<(OVector<f64, N>, f64)>;

    /// `wᵀ F_zz[(v, v_p), ·]`, `F = f(x, p)`, `z = (x, p)`: the gradient in
    /// `(x, p)` of `wᵀ (f_x(x, p) v + f_p(x, p) v_p)` as `(x`-part, `p`-part`)`
    /// (exact, hyper-dual numbers).
    fn contracted_hessian<P: Problem<N = N>>(
        &self,
        problem: &P,
        x: &OVector<f64, N>,
        p: f64,
        w: &OVector<f64, N>,
        v: (&OVector<f64, N>, f64),
    ) -> (OVector<f64, N>, f64);
}

/// Dense `f_x` ([`Problem::linearize`]) and the dense LU of `M` with partial
/// pivoting ([`Lu`], which also gives `sign det M`).
pub(crate) struct DenseSolver<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    pub(crate) lu: Option<Lu<N::Ext>>,
}

impl<N: StateDim> DenseSolver<N>
where
    DefaultAllocator: DimAllocator<N>,
{
    pub(crate) fn new() -> Self {
        DenseSolver { lu: None }
    }

    fn lu(&self) -> Result<&Lu<N::Ext>> {
        self.lu.as_ref().ok_or(super::error::ContinuationError::SingularJacobian { context: "bordered matrix not factored" })
    }
}

impl<N: StateDim> BorderedSolver<N> for DenseSolver<N>
where
    DefaultAllocator: DimAllocator<N>,
{
    type Lin = Linearization<N>;

    fn linearize<P: Problem<N = N>>(&self, problem: &P, x: &OVector<f64, N>, p: f64) -> Linearization<N> {
        linearize(problem, x, p)
    }

    fn f(lin: &Linearization<N>) -> &OVector<f64, N> {
        &lin.f
    }

    fn fp(lin: &Linearization<N>) -> &OVector<f64, N> {
        &lin.fp
    }

    fn is_finite(lin: &Linearization<N>) -> bool {
        lin.is_finite()
    }

    fn fx_norm_inf(&self, lin: &Linearization<N>) -> f64 {
        lin.fx.row_iter().map(|r| r.iter().map(|v| v.abs()).sum::<f64>()).fold(0.0f64, f64::max)
    }

    fn factor(
        &mut self,
        lin: &Linearization<N>,
        b: &OVector<f64, N>,
        c: &OVector<f64, N>,
        d: f64,
        _null: (&OVector<f64, N>, f64),
        context: &'static str,
    ) -> Result<()> {
        self.lu = None;
        self.lu = Some(Lu::new(border(&lin.fx, b, c, d), context)?);
        Ok(())
    }

    fn solve(&self, rx: &OVector<f64, N>, rp: f64) -> Result<(OVector<f64, N>, f64)> {
        let (nd, _) = rx.shape_generic();
        Ok(split_ext(&self.lu()?.solve(&extend(rx, rp)), nd))
    }

    fn solve_transpose(&self, rx: &OVector<f64, N>, rp: f64) -> Result<(OVector<f64, N>, f64)> {
        let (nd, _) = rx.shape_generic();
        Ok(split_ext(&self.lu()?.solve_transpose(&extend(rx, rp)), nd))
    }

    fn contracted_hessian<P: Problem<N = N>>(
        &self,
        problem: &P,
        x: &OVector<f64, N>,
        p: f64,
        w: &OVector<f64, N>,
        v: (&OVector<f64, N>, f64),
    ) -> (OVector<f64, N>, f64) {
        dense_contracted_hessian(problem, x, p, w, v)
    }
}

/// `wᵀ F_zz[(v, v_p), ·]` from `n + 1` hyper-dual sweeps (one per unit
/// direction `e_j` and one for `p`), for solvers without a pattern.
pub(crate) fn dense_contracted_hessian<N: StateDim, P: Problem<N = N>>(
    problem: &P,
    x: &OVector<f64, N>,
    p: f64,
    w: &OVector<f64, N>,
    v: (&OVector<f64, N>, f64),
) -> (OVector<f64, N>, f64)
where
    DefaultAllocator: DimAllocator<N>,
{
    let (nd, _) = x.shape_generic();
    let zero = OVector::<f64, N>::zeros_generic(nd, U1);
    let mut ej = zero.clone();
    let mut gx = zero.clone();
    for j in 0..nd.value() {
        ej[j] = 1.0;
        gx[j] = w.dot(&second_derivative(problem, x, p, v, (&ej, 0.0)));
        ej[j] = 0.0;
    }
    let gp = w.dot(&second_derivative(problem, x, p, v, (&zero, 1.0)));
    (gx, gp)
}
