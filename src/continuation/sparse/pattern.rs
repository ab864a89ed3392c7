//! Sparsity pattern of `f_x`, its column colouring, and the sparse Jacobian
//! assembled from one `Dual64` sweep per colour.

use crate::continuation::error::{ContinuationError, Result};
use crate::continuation::problem::Problem;
use nalgebra::{DVector, Dyn};
use num_dual::{Dual64, HyperDual64};

pub(crate) use crate::continuation::linalg::uniform;

fn bad(reason: String) -> ContinuationError {
    ContinuationError::InvalidSettings { field: "sparsity pattern", reason }
}

/// The structurally nonzero entries of the square `n × n` Jacobian `f_x`, in
/// compressed sparse column form (rows sorted and distinct within each
/// column).
///
/// An entry `(i, j)` must be listed whenever `∂f_i/∂x_j` can be nonzero
/// anywhere on the branch; entries that are listed but happen to be zero
/// cost only storage.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SparsityPattern {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
}

impl SparsityPattern {
    /// The pattern of an `n × n` matrix with the given `(row, column)`
    /// entries (any order, duplicates merged).
    ///
    /// Errors: [`ContinuationError::InvalidSettings`] (field
    /// `"sparsity pattern"`) if `n = 0` or an index is `≥ n`.
    pub fn from_entries(n: usize, entries: impl IntoIterator<Item = (usize, usize)>) -> Result<Self> {
        if n == 0 {
            return Err(bad("the dimension must be >= 1".into()));
        }
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (i, j) in entries {
            if i >= n || j >= n {
                return Err(bad(format!("entry ({i}, {j}) lies outside the {n} x {n} matrix")));
            }
            cols[j].push(i);
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for mut c in cols {
            c.sort_unstable();
            c.dedup();
            row_idx.extend_from_slice(&c);
            col_ptr.push(row_idx.len());
        }
        Ok(SparsityPattern { n, col_ptr, row_idx })
    }

    /// The band `{(i, j) : −upper ≤ i − j ≤ lower}` of an `n × n` matrix:
    /// `lower` sub- and `upper` super-diagonals (`banded(n, 1, 1)` is
    /// tridiagonal, the pattern of 3-point differences in 1-D). Errors as
    /// [`SparsityPattern::from_entries`] (`n = 0`).
    pub fn banded(n: usize, lower: usize, upper: usize) -> Result<Self> {
        Self::from_entries(n, (0..n).flat_map(|j| (j.saturating_sub(upper)..n.min(j + lower + 1)).map(move |i| (i, j))))
    }

    /// The pattern found from the derivatives of the residual: one `Dual64`
    /// sweep per column at a perturbed copy of `(x, p)` (each component moved
    /// by `10⁻³ (1 + |xᵢ|)` times a fixed pseudo-random factor in `[0.5, 1]`,
    /// so that entries which vanish only at special states such as `x = 0`
    /// are still found). Costs `n` residual evaluations: done once per run.
    ///
    /// An entry whose derivative vanishes identically at the perturbed point
    /// but not elsewhere on the branch would be missed; a problem with such
    /// entries should declare its pattern ([`super::SparseProblem::jacobian_pattern`]).
    pub fn detect<P: Problem<N = Dyn>>(problem: &P, x: &DVector<f64>, p: f64) -> Result<Self> {
        let n = x.nrows();
        if n == 0 {
            return Err(ContinuationError::DimensionMismatch { expected: 1, got: 0 });
        }
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        let mut rnd = move || 0.5 + 0.5 * uniform(&mut seed);
        let mut xd: DVector<Dual64> = x.map(|v| Dual64::from_re(v + 1e-3 * (1.0 + v.abs()) * rnd()));
        let pd = Dual64::from_re(p + 1e-3 * (1.0 + p.abs()) * rnd());
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for j in 0..n {
            xd[j].eps = 1.0;
            let r = problem.residual(&xd, pd);
            xd[j].eps = 0.0;
            if r.nrows() != n {
                return Err(ContinuationError::DimensionMismatch { expected: n, got: r.nrows() });
            }
            for (i, v) in r.iter().enumerate() {
                if v.eps != 0.0 || !v.eps.is_finite() || i == j {
                    row_idx.push(i);
                }
            }
            col_ptr.push(row_idx.len());
        }
        Ok(SparsityPattern { n, col_ptr, row_idx })
    }

    /// Dimension `n`.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of structural nonzeros.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Column pointers (length `n + 1`).
    pub fn col_ptr(&self) -> &[usize] {
        &self.col_ptr
    }

    /// Row indices, column by column.
    pub fn row_idx(&self) -> &[usize] {
        &self.row_idx
    }

    /// Row indices of column `j`.
    pub fn col(&self, j: usize) -> &[usize] {
        &self.row_idx[self.col_ptr[j]..self.col_ptr[j + 1]]
    }

    /// Position of entry `(i, j)` in the value array, if structural.
    pub fn position(&self, i: usize, j: usize) -> Option<usize> {
        let c = self.col(j);
        c.binary_search(&i).ok().map(|k| self.col_ptr[j] + k)
    }

    /// Greedy column colouring: two columns get different colours whenever
    /// they share a row (a distance-2 colouring of the column intersection
    /// graph), so that all columns of one colour can be differentiated in
    /// one dual sweep. Columns are visited in order of decreasing number of
    /// entries (largest first). A 3-point stencil gets 3 colours, a 5-point
    /// stencil on a grid 5 to 7.
    pub fn colouring(&self) -> Colouring {
        let n = self.n;
        // rows -> columns (CSR of the pattern)
        let mut row_ptr = vec![0usize; n + 1];
        for &i in &self.row_idx {
            row_ptr[i + 1] += 1;
        }
        for i in 0..n {
            row_ptr[i + 1] += row_ptr[i];
        }
        let mut fill = row_ptr.clone();
        let mut row_cols = vec![0usize; self.nnz()];
        for j in 0..n {
            for &i in self.col(j) {
                row_cols[fill[i]] = j;
                fill[i] += 1;
            }
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&j| std::cmp::Reverse(self.col_ptr[j + 1] - self.col_ptr[j]));
        let mut colour = vec![usize::MAX; n];
        let mut mark: Vec<usize> = Vec::new();
        let mut n_colours = 0;
        for &j in &order {
            for &i in self.col(j) {
                for &k in &row_cols[row_ptr[i]..row_ptr[i + 1]] {
                    let c = colour[k];
                    if c != usize::MAX {
                        mark[c] = j + 1;
                    }
                }
            }
            let c = (0..n_colours).find(|&c| mark[c] != j + 1).unwrap_or(n_colours);
            if c == n_colours {
                n_colours += 1;
                mark.push(0);
            }
            colour[j] = c;
        }
        let mut members = vec![Vec::new(); n_colours];
        for (j, &c) in colour.iter().enumerate() {
            members[c].push(j);
        }
        Colouring { colour, members }
    }
}

/// A colouring of the columns of a [`SparsityPattern`] with no two columns of
/// one colour sharing a row.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Colouring {
    colour: Vec<usize>,
    members: Vec<Vec<usize>>,
}

impl Colouring {
    /// Number of colours (dual sweeps per Jacobian, plus one for `f_p`).
    pub fn n_colours(&self) -> usize {
        self.members.len()
    }

    /// Colour of column `j`.
    pub fn colour(&self, j: usize) -> usize {
        self.colour[j]
    }

    /// The columns of colour `c`.
    pub fn members(&self, c: usize) -> &[usize] {
        &self.members[c]
    }
}

/// `f`, `f_x` (values on a [`SparsityPattern`]) and `f_p` at one point.
#[derive(Clone, Debug)]
pub struct SparseLinearization {
    /// `f(x, p)`.
    pub f: DVector<f64>,
    /// Values of `f_x` in the order of the pattern's entries.
    pub fx: Vec<f64>,
    /// `f_p(x, p)`.
    pub fp: DVector<f64>,
}

impl SparseLinearization {
    /// `true` if every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.f.iter().chain(self.fx.iter()).chain(self.fp.iter()).all(|v| v.is_finite())
    }

    /// `y = f_x v` (sparse product).
    pub fn fx_mul(&self, pattern: &SparsityPattern, v: &DVector<f64>) -> DVector<f64> {
        let mut y = DVector::zeros(pattern.n);
        for j in 0..pattern.n {
            let vj = v[j];
            for k in pattern.col_ptr[j]..pattern.col_ptr[j + 1] {
                y[pattern.row_idx[k]] += self.fx[k] * vj;
            }
        }
        y
    }
}

/// `f`, `f_x`, `f_p` at `(x, p)` from `c + 1` `Dual64` sweeps (`c` colours):
/// the sweep of colour `c` seeds `ε = 1` on all its columns at once, so that
/// `ε`-part of `f_i` is `∂f_i/∂x_j` for the only column `j` of that colour with
/// `(i, j)` in the pattern; the last sweep seeds `p`.
///
/// Entries of the derivative outside the pattern are not read: a wrong
/// pattern gives a wrong Jacobian (the detected pattern is always right at
/// the point where it was detected, see [`SparsityPattern::detect`]).
pub fn linearize_coloured<P: Problem<N = Dyn>>(
    problem: &P,
    pattern: &SparsityPattern,
    colouring: &Colouring,
    x: &DVector<f64>,
    p: f64,
) -> SparseLinearization {
    let n = pattern.n;
    let mut xd: DVector<Dual64> = x.map(Dual64::from_re);
    let mut fx = vec![0.0; pattern.nnz()];
    for c in 0..colouring.n_colours() {
        for &j in colouring.members(c) {
            xd[j].eps = 1.0;
        }
        let r = problem.residual(&xd, Dual64::from_re(p));
        for &j in colouring.members(c) {
            xd[j].eps = 0.0;
            for k in pattern.col_ptr[j]..pattern.col_ptr[j + 1] {
                fx[k] = r[pattern.row_idx[k]].eps;
            }
        }
    }
    let r = problem.residual(&xd, Dual64::new(p, 1.0));
    let f = DVector::from_iterator(n, r.iter().map(|d| d.re));
    let fp = DVector::from_iterator(n, r.iter().map(|d| d.eps));
    SparseLinearization { f, fx, fp }
}

/// The derivatives of `f_x(x, p) v + f_p(x, p) v_p` for a fixed `(v, v_p)`:
/// the matrix `H = ∂(f_x v + f_p v_p)/∂x` (values on the pattern of `f_x`,
/// which holds it) and the vector `∂(f_x v + f_p v_p)/∂p`, exact, from one
/// `HyperDual64` sweep per colour (`ε₁` along `(v, v_p)`, `ε₂` on the
/// colour's columns) plus one for `p`.
pub(crate) fn directional_hessian<P: Problem<N = Dyn>>(
    problem: &P,
    pattern: &SparsityPattern,
    colouring: &Colouring,
    x: &DVector<f64>,
    p: f64,
    (v, vp): (&DVector<f64>, f64),
) -> (Vec<f64>, DVector<f64>) {
    let mut xd: DVector<HyperDual64> = x.zip_map(v, |xi, vi| HyperDual64::new(xi, vi, 0.0, 0.0));
    let pd = HyperDual64::new(p, vp, 0.0, 0.0);
    let mut h = vec![0.0; pattern.nnz()];
    for c in 0..colouring.n_colours() {
        for &j in colouring.members(c) {
            xd[j].eps2 = 1.0;
        }
        let r = problem.residual(&xd, pd);
        for &j in colouring.members(c) {
            xd[j].eps2 = 0.0;
            for k in pattern.col_ptr[j]..pattern.col_ptr[j + 1] {
                h[k] = r[pattern.row_idx[k]].eps1eps2;
            }
        }
    }
    let r = problem.residual(&xd, HyperDual64::new(p, vp, 1.0, 0.0));
    (h, r.map(|d| d.eps1eps2))
}

/// Directional derivative `f_x v + f_p v_p` at `(x, p)` from one `Dual64`
/// sweep (the matrix-free Jacobian–vector product), together with `f(x, p)`.
pub fn jacobian_vector_product<P: Problem<N = Dyn>>(
    problem: &P,
    x: &DVector<f64>,
    p: f64,
    v: &DVector<f64>,
    vp: f64,
) -> (DVector<f64>, DVector<f64>) {
    let xd = x.zip_map(v, Dual64::new);
    let r = problem.residual(&xd, Dual64::new(p, vp));
    (r.map(|d| d.re), r.map(|d| d.eps))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colouring_separates_columns_sharing_a_row() {
        // tridiagonal: 3 colours
        let n = 50;
        let tri = SparsityPattern::from_entries(
            n,
            (0..n).flat_map(|i| [(i, i), (i, i.saturating_sub(1)), (i, (i + 1).min(n - 1))]),
        )
        .unwrap();
        let col = tri.colouring();
        assert_eq!(col.n_colours(), 3);
        for j in 0..n {
            for k in 0..n {
                if j != k && col.colour(j) == col.colour(k) {
                    let shared = tri.col(j).iter().any(|i| tri.col(k).contains(i));
                    assert!(!shared, "columns {j} and {k} share a row");
                }
            }
        }
        // the band constructor: the same tridiagonal pattern, and a lower band
        assert_eq!(SparsityPattern::banded(n, 1, 1).unwrap(), tri);
        let low = SparsityPattern::banded(7, 2, 0).unwrap();
        for i in 0..7 {
            for j in 0..7 {
                assert_eq!(low.position(i, j).is_some(), i >= j && i - j <= 2, "({i}, {j})");
            }
        }
        assert!(SparsityPattern::banded(0, 1, 1).is_err());
        assert!(SparsityPattern::from_entries(3, [(0, 3)]).is_err());
        assert!(SparsityPattern::from_entries(0, []).is_err());
    }
}
