//! The sparse [`BorderedSolver`]: coloured Jacobians and the sparse LU of the
//! bordered matrix, for the engine's one corrector and fold solver.

use super::lu::BorderedLu;
use super::pattern::{directional_hessian, linearize_coloured, Colouring, SparseLinearization, SparsityPattern};
use crate::continuation::error::Result;
use crate::continuation::problem::Problem;
use crate::continuation::solver::BorderedSolver;
use nalgebra::{DVector, Dyn};

/// `f_x` on a [`SparsityPattern`] from coloured dual sweeps, and faer's sparse
/// LU of `[[f_x, b], [cᵀ, d]]` with cached symbolic factorisations.
pub(crate) struct SparseSolver {
    pub(crate) pattern: SparsityPattern,
    pub(crate) colouring: Colouring,
    bordered: BorderedLu,
    rhs: Vec<f64>,
}

impl SparseSolver {
    pub(crate) fn new(pattern: SparsityPattern) -> Result<Self> {
        let colouring = pattern.colouring();
        let bordered = BorderedLu::new(&pattern)?;
        let rhs = vec![0.0; pattern.n() + 1];
        Ok(SparseSolver { pattern, colouring, bordered, rhs })
    }

    /// The solver on the problem's declared pattern, or on the pattern
    /// detected at `(x, p)` ([`SparsityPattern::detect`]).
    pub(crate) fn for_problem<P: super::SparseProblem>(problem: &P, x: &DVector<f64>, p: f64) -> Result<Self> {
        let pattern = match problem.jacobian_pattern() {
            Some(pt) => {
                if pt.n() != x.nrows() {
                    return Err(crate::continuation::error::ContinuationError::DimensionMismatch { expected: x.nrows(), got: pt.n() });
                }
                pt
            }
            None => SparsityPattern::detect(problem, x, p)?,
        };
        Self::new(pattern)
    }

    /// The bordered LU of the last [`BorderedSolver::factor`].
    pub(crate) fn bordered(&self) -> &BorderedLu {
        &self.bordered
    }

    /// `M⁻¹ (r_x, r_p)` or `M⁻ᵀ (r_x, r_p)`.
    fn solve_with(&self, rx: &DVector<f64>, rp: f64, transpose: bool) -> Result<(DVector<f64>, f64)> {
        let n = self.pattern.n();
        let mut z = self.rhs.clone();
        z[..n].copy_from_slice(rx.as_slice());
        z[n] = rp;
        if transpose {
            self.bordered.solve_transpose_in_place(&mut z)?;
        } else {
            self.bordered.solve_in_place(&mut z)?;
        }
        Ok((DVector::from_column_slice(&z[..n]), z[n]))
    }
}

/// Index of the largest `|component|` of `(x, p)` (`n` for `p`).
fn largest(x: &DVector<f64>, p: f64) -> usize {
    let (mut k, mut big) = (x.nrows(), p.abs());
    for (j, v) in x.iter().enumerate() {
        if v.abs() > big {
            big = v.abs();
            k = j;
        }
    }
    k
}

impl BorderedSolver<Dyn> for SparseSolver {
    type Lin = SparseLinearization;

    fn linearize<P: Problem<N = Dyn>>(&self, problem: &P, x: &DVector<f64>, p: f64) -> SparseLinearization {
        linearize_coloured(problem, &self.pattern, &self.colouring, x, p)
    }

    fn f(lin: &SparseLinearization) -> &DVector<f64> {
        &lin.f
    }

    fn fp(lin: &SparseLinearization) -> &DVector<f64> {
        &lin.fp
    }

    fn is_finite(lin: &SparseLinearization) -> bool {
        lin.is_finite()
    }

    fn fx_norm_inf(&self, lin: &SparseLinearization) -> f64 {
        let mut rows = vec![0.0; self.pattern.n()];
        for (&i, v) in self.pattern.row_idx().iter().zip(&lin.fx) {
            rows[i] += v.abs();
        }
        rows.into_iter().fold(0.0f64, f64::max)
    }

    fn factor(
        &mut self,
        lin: &SparseLinearization,
        b: &DVector<f64>,
        c: &DVector<f64>,
        d: f64,
        null: (&DVector<f64>, f64),
        _context: &'static str,
    ) -> Result<()> {
        let k = largest(null.0, null.1);
        self.bordered.factor(&self.pattern, &lin.fx, b.as_slice(), c.as_slice(), d, k)
    }

    /// The rank-one (Sherman–Morrison) part of the bordered LU carries the
    /// last row: a new one costs one transposed solve.
    fn reborder(&mut self, c: &DVector<f64>, d: f64) -> Result<bool> {
        self.bordered.set_border(c.as_slice(), d).map(|()| true)
    }

    fn solve(&self, rx: &DVector<f64>, rp: f64) -> Result<(DVector<f64>, f64)> {
        self.solve_with(rx, rp, false)
    }

    fn solve_transpose(&self, rx: &DVector<f64>, rp: f64) -> Result<(DVector<f64>, f64)> {
        self.solve_with(rx, rp, true)
    }

    /// `(Hᵀ w, wᵀ ∂(F_z v̂)/∂p)` with `H = ∂(F_z v̂)/∂x`, `v̂ = (v, v_p)`,
    /// from [`directional_hessian`] (one `HyperDual64` sweep per colour plus
    /// one for `p`: `H` has the pattern of `f_x`, so the colouring separates
    /// its columns too).
    fn contracted_hessian<P: Problem<N = Dyn>>(
        &self,
        problem: &P,
        x: &DVector<f64>,
        p: f64,
        w: &DVector<f64>,
        (v, vp): (&DVector<f64>, f64),
    ) -> (DVector<f64>, f64) {
        let (h, fxp_v) = directional_hessian(problem, &self.pattern, &self.colouring, x, p, (v, vp));
        let gx = DVector::from_fn(self.pattern.n(), |j, _| self.pattern.col(j).iter().zip(&h[self.pattern.col_ptr()[j]..]).map(|(&i, hk)| w[i] * hk).sum());
        let gp = fxp_v.dot(w);
        (gx, gp)
    }
}
