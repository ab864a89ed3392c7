//! Sparse LU factorisations (faer) of the bordered Jacobian
//! `[[f_x, f_p], [c_xᵀ, c_p]]` and of the shifted Jacobian `f_x − σ I`, each
//! with its symbolic factorisation (column ordering, elimination structure)
//! computed once and reused for every numeric factorisation along the branch.

use super::pattern::SparsityPattern;
use crate::continuation::error::{ContinuationError, Result};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::lu::{factorize_symbolic_lu, LuRef, LuSymbolicParams, NumericLu, SymbolicLu};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par};
use std::cell::RefCell;

/// A fixed sparsity structure with a reusable symbolic LU (COLAMD ordering;
/// supernodal when its flop estimate says so, as faer decides, at a lower
/// threshold than faer's default because the factorisation is repeated
/// along the branch), the last numeric factorisation and the workspace of
/// both (no allocation per factorisation or solve once sized).
pub(crate) struct SparseFactor {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    factored: bool,
    mem: RefCell<MemBuffer>,
    context: &'static str,
}

impl SparseFactor {
    pub(crate) fn new(n: usize, col_ptr: Vec<usize>, row_idx: Vec<usize>, context: &'static str) -> Result<Self> {
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let params = LuSymbolicParams { supernodal_flop_ratio_threshold: SupernodalThreshold(0.25), ..Default::default() };
        let symbolic = factorize_symbolic_lu(sym, params).map_err(|_| ContinuationError::SingularJacobian { context })?;
        let par = Par::Seq;
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_lu_scratch::<f64>(par, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, par),
            symbolic.solve_transpose_in_place_scratch::<f64>(1, par),
        ]);
        let mem = RefCell::new(MemBuffer::new(req));
        Ok(SparseFactor { n, col_ptr, row_idx, symbolic, numeric: NumericLu::new(), factored: false, mem, context })
    }

    /// Numeric factorisation of the matrix with this structure and `values`.
    pub(crate) fn factor(&mut self, values: &[f64]) -> Result<()> {
        self.factored = false;
        if values.iter().any(|v| !v.is_finite()) {
            return Err(ContinuationError::NonFinite { context: self.context });
        }
        let sym = SymbolicSparseColMatRef::new_checked(self.n, self.n, &self.col_ptr, None, &self.row_idx);
        let a = SparseColMatRef::new(sym, values);
        let mut mem = self.mem.borrow_mut();
        self.symbolic
            .factorize_numeric_lu(&mut self.numeric, a, Par::Seq, MemStack::new(&mut mem), Default::default())
            .map_err(|_| ContinuationError::SingularJacobian { context: self.context })?;
        self.factored = true;
        Ok(())
    }

    fn solve_with(&self, b: &mut [f64], transpose: bool) -> Result<()> {
        if !self.factored {
            return Err(ContinuationError::SingularJacobian { context: self.context });
        }
        let lu = LuRef::new_unchecked(&self.symbolic, &self.numeric);
        let mut mem = self.mem.borrow_mut();
        let rhs = MatMut::from_column_major_slice_mut(b, self.n, 1);
        if transpose {
            lu.solve_transpose_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut mem));
        } else {
            lu.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut mem));
        }
        if b.iter().any(|v| !v.is_finite()) {
            return Err(ContinuationError::SingularJacobian { context: self.context });
        }
        Ok(())
    }

    /// Solve `A y = b` in place; a non-finite solution (zero pivot) is
    /// [`ContinuationError::SingularJacobian`].
    pub(crate) fn solve_in_place(&self, b: &mut [f64]) -> Result<()> {
        self.solve_with(b, false)
    }

    /// Solve `Aᵀ y = b` in place.
    pub(crate) fn solve_transpose_in_place(&self, b: &mut [f64]) -> Result<()> {
        self.solve_with(b, true)
    }
}

/// A bordered matrix `M = [[f_x, b], [c_xᵀ, c_p]]` of size `n + 1`
/// (`b = f_p` on the pseudo-arclength system).
///
/// A dense last row would make the symbolic LU dense (the structure of the
/// LU factors with partial pivoting is bounded by that of `MᵀM`), so `M` is
/// factored as a rank-one update of the sparse matrix
/// `M₀ = [[f_x, f_p], [c_k e_kᵀ]]` whose last row keeps only the entry `k`
/// where the tangent `τ` (a null vector of `[f_x, b]`) is largest (Keller's
/// local parametrisation, regular wherever the branch is): with
/// `M = M₀ + e_{n+1} uᵀ`, `M⁻¹ r = y − w (uᵀ y) / (1 + uᵀ w)`, `y = M₀⁻¹ r`,
/// `w = M₀⁻¹ e_{n+1}`, and `M⁻ᵀ r = y' − w' y'_{n+1} / (1 + uᵀ w)`,
/// `y' = M₀⁻ᵀ r`, `w' = M₀⁻ᵀ u` (Sherman–Morrison). One symbolic
/// factorisation per index `k` in use is kept.
pub(crate) struct BorderedLu {
    n: usize,
    cache: Vec<(usize, SparseFactor)>,
    current: usize,
    values: Vec<f64>,
    u: Vec<f64>,
    w: Vec<f64>,
    wt: Vec<f64>,
    denom: f64,
    /// Last-row entry `(k, c_k)` of the factored `M₀`.
    k: usize,
    ck: f64,
    /// Number of numeric factorisations so far.
    pub(crate) count: u64,
}

impl BorderedLu {
    pub(crate) fn new(pattern: &SparsityPattern) -> Result<Self> {
        let n = pattern.n();
        let mut me = BorderedLu { n, cache: Vec::new(), current: 0, values: Vec::new(), u: vec![0.0; n + 1], w: vec![0.0; n + 1], wt: vec![0.0; n + 1], denom: 1.0, k: n, ck: 0.0, count: 0 };
        me.select(pattern, n)?;
        Ok(me)
    }

    /// Make the structure with last-row entry `k` current.
    fn select(&mut self, pattern: &SparsityPattern, k: usize) -> Result<()> {
        if let Some(pos) = self.cache.iter().position(|(kk, _)| *kk == k) {
            self.current = pos;
            return Ok(());
        }
        let n = self.n;
        let mut col_ptr = Vec::with_capacity(n + 2);
        let mut row_idx = Vec::with_capacity(pattern.nnz() + n + 2);
        col_ptr.push(0);
        for j in 0..n {
            row_idx.extend_from_slice(pattern.col(j));
            if j == k {
                row_idx.push(n);
            }
            col_ptr.push(row_idx.len());
        }
        row_idx.extend(0..=n);
        col_ptr.push(row_idx.len());
        let f = SparseFactor::new(n + 1, col_ptr, row_idx, "sparse bordered Jacobian")?;
        self.cache.push((k, f));
        self.current = self.cache.len() - 1;
        Ok(())
    }

    /// Factor `[[f_x, b], [c_xᵀ, c_p]]`, with `k` the index of the largest
    /// tangent component (`n` for the parameter).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn factor(&mut self, pattern: &SparsityPattern, fx: &[f64], b: &[f64], cx: &[f64], cp: f64, k: usize) -> Result<()> {
        let n = self.n;
        self.select(pattern, k)?;
        let nnz = pattern.nnz() + n + 1 + usize::from(k < n);
        self.values.clear();
        self.values.reserve(nnz);
        for j in 0..n {
            let (a, b) = (pattern.col_ptr()[j], pattern.col_ptr()[j + 1]);
            self.values.extend_from_slice(&fx[a..b]);
            if j == k {
                self.values.push(cx[j]);
            }
        }
        self.values.extend_from_slice(b);
        self.values.push(if k == n { cp } else { 0.0 });
        self.count += 1;
        self.k = n + 1;
        let factor = &mut self.cache[self.current].1;
        factor.factor(&self.values)?;
        self.w.iter_mut().for_each(|v| *v = 0.0);
        self.w[n] = 1.0;
        factor.solve_in_place(&mut self.w)?;
        self.k = k;
        self.ck = if k == n { cp } else { cx[k] };
        self.set_border(cx, cp)
    }

    /// Replace the last row by `(c_xᵀ, c_p)` keeping the factored `M₀`: only
    /// the rank-one update changes (`u = (c_x, c_p) − c_k e_k`, one solve with
    /// `M₀ᵀ`). Errors as [`BorderedLu::factor`]; also when nothing is factored.
    pub(crate) fn set_border(&mut self, cx: &[f64], cp: f64) -> Result<()> {
        let n = self.n;
        if self.k > n {
            return Err(ContinuationError::SingularJacobian { context: "sparse bordered Jacobian" });
        }
        self.u[..n].copy_from_slice(cx);
        self.u[n] = cp;
        self.u[self.k] -= self.ck;
        let factor = &self.cache[self.current].1;
        self.wt.copy_from_slice(&self.u);
        factor.solve_transpose_in_place(&mut self.wt)?;
        let uw: f64 = self.u.iter().zip(&self.w).map(|(a, b)| a * b).sum();
        self.denom = 1.0 + uw;
        let regular = self.denom.abs() > 64.0 * f64::EPSILON * (1.0 + uw.abs());
        if !regular {
            return Err(ContinuationError::SingularJacobian { context: "sparse bordered Jacobian" });
        }
        Ok(())
    }

    pub(crate) fn solve_in_place(&self, b: &mut [f64]) -> Result<()> {
        self.cache[self.current].1.solve_in_place(b)?;
        let uy: f64 = self.u.iter().zip(b.iter()).map(|(a, c)| a * c).sum();
        let t = uy / self.denom;
        for (bi, wi) in b.iter_mut().zip(&self.w) {
            *bi -= wi * t;
        }
        Ok(())
    }

    pub(crate) fn solve_transpose_in_place(&self, b: &mut [f64]) -> Result<()> {
        self.cache[self.current].1.solve_transpose_in_place(b)?;
        let t = b[self.n] / self.denom;
        for (bi, wi) in b.iter_mut().zip(&self.wt) {
            *bi -= wi * t;
        }
        Ok(())
    }
}

/// `f_x − σ I` on the pattern of `f_x` plus the diagonal.
pub(crate) struct ShiftedLu {
    /// For each entry of the shifted structure: the index into the `f_x`
    /// values, or `usize::MAX` for an added diagonal.
    source: Vec<usize>,
    diag: Vec<usize>,
    factor: SparseFactor,
    values: Vec<f64>,
    pub(crate) shift: f64,
}

impl ShiftedLu {
    pub(crate) fn new(pattern: &SparsityPattern) -> Result<Self> {
        let n = pattern.n();
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        let mut source = Vec::new();
        let mut diag = vec![0usize; n];
        col_ptr.push(0);
        for j in 0..n {
            let base = pattern.col_ptr()[j];
            let col = pattern.col(j);
            let mut placed = false;
            for (k, &i) in col.iter().enumerate() {
                if !placed && i > j {
                    diag[j] = row_idx.len();
                    row_idx.push(j);
                    source.push(usize::MAX);
                    placed = true;
                }
                if i == j {
                    diag[j] = row_idx.len();
                    placed = true;
                }
                row_idx.push(i);
                source.push(base + k);
            }
            if !placed {
                diag[j] = row_idx.len();
                row_idx.push(j);
                source.push(usize::MAX);
            }
            col_ptr.push(row_idx.len());
        }
        let values = vec![0.0; row_idx.len()];
        let factor = SparseFactor::new(n, col_ptr, row_idx, "shifted Jacobian f_x - sigma I")?;
        Ok(ShiftedLu { source, diag, factor, values, shift: 0.0 })
    }

    /// Factor `f_x − σ I`.
    pub(crate) fn factor(&mut self, fx: &[f64], sigma: f64) -> Result<()> {
        for (v, &s) in self.values.iter_mut().zip(&self.source) {
            *v = if s == usize::MAX { 0.0 } else { fx[s] };
        }
        for &d in &self.diag {
            self.values[d] -= sigma;
        }
        self.shift = sigma;
        self.factor.factor(&self.values)
    }

    /// Solve `(f_x − σ I) y = b` in place with the last factorisation.
    pub(crate) fn solve_in_place(&self, b: &mut [f64]) -> Result<()> {
        self.factor.solve_in_place(b)
    }
}

/// The real form of `f_x − s I` for a complex shift `s = a + ib`, of size
/// `2n` with the real and imaginary parts interleaved
/// (`z = (Re z₀, Im z₀, Re z₁, …)`):
///
/// ```text
/// Re[(f_x − sI) z]_i = Σ_j f_ij Re z_j − a Re z_i + b Im z_i,
/// Im[(f_x − sI) z]_i = Σ_j f_ij Im z_j − a Im z_i − b Re z_i.
/// ```
///
/// Its transpose is the real form of `f_xᵀ − s̄ I`, so the same factorisation
/// solves with `f_x − sI` and with `f_xᵀ − s̄ I`. The structure (the pattern
/// of `f_x` twice, plus the diagonal and the `±b` couplings) is fixed: one
/// symbolic factorisation for every shift.
pub(crate) struct ComplexShiftedLu {
    n: usize,
    /// Per entry of the `2n` structure: the index into the `f_x` values
    /// (`usize::MAX` for none) and the coefficients of `a` and `b`.
    source: Vec<(usize, f64, f64)>,
    factor: SparseFactor,
    values: Vec<f64>,
}

impl ComplexShiftedLu {
    pub(crate) fn new(pattern: &SparsityPattern) -> Result<Self> {
        let n = pattern.n();
        let mut col_ptr = Vec::with_capacity(2 * n + 1);
        let mut row_idx = Vec::new();
        let mut source = Vec::new();
        col_ptr.push(0);
        let mut col: Vec<(usize, (usize, f64, f64))> = Vec::new();
        for j in 0..n {
            for part in 0..2 {
                // column 2j + part: f_x on the rows of the same part, −a on
                // the diagonal, ∓b on the other part's row of the same cell
                col.clear();
                let base = pattern.col_ptr()[j];
                col.extend(pattern.col(j).iter().enumerate().map(|(k, &i)| (2 * i + part, (base + k, 0.0, 0.0))));
                col.push((2 * j + part, (usize::MAX, -1.0, 0.0)));
                col.push((2 * j + 1 - part, (usize::MAX, 0.0, if part == 0 { -1.0 } else { 1.0 })));
                col.sort_by_key(|e| e.0);
                let mut last = usize::MAX;
                for &(i, (s, ca, cb)) in col.iter() {
                    if i == last {
                        let e = source.last_mut().expect("a previous entry");
                        let e: &mut (usize, f64, f64) = e;
                        if s != usize::MAX {
                            e.0 = s;
                        }
                        e.1 += ca;
                        e.2 += cb;
                    } else {
                        row_idx.push(i);
                        source.push((s, ca, cb));
                        last = i;
                    }
                }
                col_ptr.push(row_idx.len());
            }
        }
        let values = vec![0.0; row_idx.len()];
        let factor = SparseFactor::new(2 * n, col_ptr, row_idx, "complex shifted Jacobian f_x - s I")?;
        Ok(ComplexShiftedLu { n, source, factor, values })
    }

    /// Factor the real form of `f_x − s I`.
    pub(crate) fn factor(&mut self, fx: &[f64], s: nalgebra::Complex<f64>) -> Result<()> {
        for (v, &(k, ca, cb)) in self.values.iter_mut().zip(&self.source) {
            *v = if k == usize::MAX { 0.0 } else { fx[k] } + ca * s.re + cb * s.im;
        }
        self.factor.factor(&self.values)
    }

    /// `(f_x − sI)⁻¹ r` (`transpose = false`) or `(f_xᵀ − s̄ I)⁻¹ r`.
    pub(crate) fn solve(&self, r: &[nalgebra::Complex<f64>], transpose: bool) -> Result<Vec<nalgebra::Complex<f64>>> {
        let mut z: Vec<f64> = r.iter().flat_map(|c| [c.re, c.im]).collect();
        debug_assert_eq!(z.len(), 2 * self.n);
        if transpose {
            self.factor.solve_transpose_in_place(&mut z)?;
        } else {
            self.factor.solve_in_place(&mut z)?;
        }
        Ok(z.chunks_exact(2).map(|c| nalgebra::Complex::new(c[0], c[1])).collect())
    }
}
