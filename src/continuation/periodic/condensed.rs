//! Block-structured solution of the collocation Newton systems: AUTO's
//! *condensation of parameters*, then a pivoted block elimination of the
//! mesh-point unknowns.
//!
//! The Jacobian of the collocation system has, for each mesh interval `j`, a
//! block of `n·NCOL` equations in the unknowns of that interval: the
//! `(NCOL − 1) n` interior node values, the mesh-point values `u_j`,
//! `u_{j+1}`, and `(T, p)`; the phase and the arclength rows are dense.
//!
//! 1. **Local condensation.** In each interval the interior unknowns are
//!    eliminated by Gaussian elimination with partial pivoting over the
//!    interval's `n·NCOL` rows ([`PartialLu`]); the last `n` rows become
//!    `A_j u_j + C_j u_{j+1} + D_j (T, p) = r_j`. Cost `O(NTST (n NCOL)³)`.
//! 2. **Border rows.** The interior coefficients of the phase and arclength
//!    rows are eliminated with the same factors.
//! 3. **Mesh points.** The cyclic block-bidiagonal system in
//!    `u_1, …, u_{NTST−1}` (with `u_NTST = u_0`) is reduced interval by
//!    interval, pivoting over the `2n` rows that contain `u_k`, down to the
//!    `(n + 2)²` system in `(u_0, T, p)`, solved by a dense LU. Cost
//!    `O(NTST n³)`.
//!
//! The factors are kept, so a new right-hand side costs `O(NTST (n NCOL)²)`
//! (the chord iterations of the Newton corrector). The same reduced blocks
//! give the discrete variational equation `v_{j+1} = −C_j^{-1} A_j v_j`,
//! whose product over the intervals is the monodromy matrix.

use super::super::error::{ContinuationError, Result};
use super::super::problem::{DimAllocator, Problem};
use super::collocation::{LastRow, Orbit, PhaseRef, Scheme};
use nalgebra::{DMatrix, DefaultAllocator, OVector, U1};
use std::sync::Arc;

fn singular(context: &'static str) -> ContinuationError {
    ContinuationError::SingularJacobian { context }
}

/// Gaussian elimination with row pivoting of the first `p` columns of a
/// row-major `rows × cols` block (`p ≤ rows`). The multipliers are stored
/// below the diagonal, whole rows swapped (as LAPACK's `getrf`).
#[derive(Clone, Debug)]
pub(crate) struct PartialLu {
    rows: usize,
    cols: usize,
    p: usize,
    a: Vec<f64>,
    perm: Vec<usize>,
}

/// Call `$fixed::<cols>(args…)` with `cols` a constant for the block widths
/// of the common systems (`n ≤ 4` with `NCOL = 4`: interval blocks
/// `(NCOL + 1) n + 2`, mesh-point steps `3n + 2`, the final `n + 2`), so that
/// the rows are fixed-size arrays (compile-time strides and bounds, no bounds
/// checks in the inner loops); any other width runs `$dynamic(cols, args…)`,
/// the same arithmetic on a flat row-major slice.
macro_rules! by_cols {
    ($cols:expr, $fixed:ident, $dynamic:ident($($arg:expr),*)) => {
        match $cols {
            4 => $fixed::<4>($($arg),*),
            5 => $fixed::<5>($($arg),*),
            6 => $fixed::<6>($($arg),*),
            8 => $fixed::<8>($($arg),*),
            11 => $fixed::<11>($($arg),*),
            12 => $fixed::<12>($($arg),*),
            14 => $fixed::<14>($($arg),*),
            17 => $fixed::<17>($($arg),*),
            22 => $fixed::<22>($($arg),*),
            c => $dynamic(c, $($arg),*),
        }
    };
}

/// Row-pivoted elimination of the first `p` columns of the rows `a` (see
/// [`PartialLu::new`]); `false` on a zero or non-finite pivot.
#[inline(always)]
fn eliminate_rows<R: AsRef<[f64]> + AsMut<[f64]>>(a: &mut [R], p: usize, perm: &mut Vec<usize>) -> bool {
    for c in 0..p {
        let mut rb = c;
        let mut best = a[c].as_ref()[c].abs();
        for (r, row) in a.iter().enumerate().skip(c + 1) {
            let v = row.as_ref()[c].abs();
            if v > best {
                best = v;
                rb = r;
            }
        }
        if !(best > 0.0) || !best.is_finite() {
            return false;
        }
        a.swap(c, rb);
        perm.push(rb);
        let (top, bot) = a.split_at_mut(c + 1);
        let prow = &top[c].as_ref()[c..];
        let piv = prow[0];
        for row in bot.iter_mut() {
            let row = &mut row.as_mut()[c..];
            let l = row[0] / piv;
            row[0] = l;
            if l != 0.0 {
                for (x, y) in row[1..].iter_mut().zip(&prow[1..]) {
                    *x -= l * y;
                }
            }
        }
    }
    true
}

#[inline(always)]
fn eliminate<const C: usize>(a: &mut [f64], p: usize, perm: &mut Vec<usize>) -> bool {
    eliminate_rows(a.as_chunks_mut::<C>().0, p, perm)
}

fn eliminate_dyn(cols: usize, a: &mut [f64], p: usize, perm: &mut Vec<usize>) -> bool {
    // owned rows, so that the row swaps move the data
    let mut rows: Vec<Vec<f64>> = a.chunks_exact(cols).map(<[f64]>::to_vec).collect();
    let ok = eliminate_rows(&mut rows, p, perm);
    for (dst, src) in a.chunks_exact_mut(cols).zip(&rows) {
        dst.copy_from_slice(src);
    }
    ok
}

/// `b ← L⁻¹ P b`: the swaps, then the unit lower factor row by row
/// (`b_r −= Σ_{c < min(r, p)} L_rc b_c`, contiguous in the row).
#[inline(always)]
fn apply_lower_rows<R: AsRef<[f64]>>(a: &[R], perm: &[usize], p: usize, b: &mut [f64]) {
    for (c, &r) in perm.iter().enumerate() {
        b.swap(c, r);
    }
    for (r, row) in a.iter().enumerate().skip(1) {
        let k = r.min(p);
        let s: f64 = row.as_ref()[..k].iter().zip(&b[..k]).map(|(l, x)| l * x).sum();
        b[r] -= s;
    }
}

#[inline(always)]
fn apply_lower<const C: usize>(lu: &PartialLu, b: &mut [f64]) {
    apply_lower_rows(lu.a.as_chunks::<C>().0, &lu.perm, lu.p, b)
}

fn apply_lower_dyn(cols: usize, lu: &PartialLu, b: &mut [f64]) {
    let rows: Vec<&[f64]> = lu.a.chunks_exact(cols).collect();
    apply_lower_rows(&rows, &lu.perm, lu.p, b)
}

#[inline(always)]
fn upper_solve_rows<R: AsRef<[f64]>>(a: &[R], p: usize, b: &[f64], x_rest: &[f64], out: &mut [f64]) {
    for c in (0..p).rev() {
        let row = a[c].as_ref();
        let mut v = b[c];
        for q in c + 1..p {
            v -= row[q] * out[q];
        }
        for (r, x) in row[p..].iter().zip(x_rest) {
            v -= r * x;
        }
        out[c] = v / row[c];
    }
}

#[inline(always)]
fn upper_solve<const C: usize>(lu: &PartialLu, b: &[f64], x_rest: &[f64], out: &mut [f64]) {
    upper_solve_rows(lu.a.as_chunks::<C>().0, lu.p, b, x_rest, out)
}

fn upper_solve_dyn(cols: usize, lu: &PartialLu, b: &[f64], x_rest: &[f64], out: &mut [f64]) {
    let rows: Vec<&[f64]> = lu.a.chunks_exact(cols).collect();
    upper_solve_rows(&rows, lu.p, b, x_rest, out)
}

impl PartialLu {
    pub fn new(mut a: Vec<f64>, rows: usize, cols: usize, p: usize, context: &'static str) -> Result<Self> {
        debug_assert!(a.len() == rows * cols && p <= rows && p <= cols);
        let mut perm = Vec::with_capacity(p);
        if !by_cols!(cols, eliminate, eliminate_dyn(&mut a, p, &mut perm)) {
            return Err(singular(context));
        }
        Ok(PartialLu { rows, cols, p, a, perm })
    }

    /// `b ← L⁻¹ P b` (length `rows`): all row swaps first, then the unit
    /// lower factor (the multipliers moved with their rows).
    pub fn apply(&self, b: &mut [f64]) {
        debug_assert_eq!(b.len(), self.rows);
        by_cols!(self.cols, apply_lower, apply_lower_dyn(self, b))
    }

    /// Entry of the eliminated block in row `r`, column `p + q`.
    #[inline]
    pub fn rest(&self, r: usize, q: usize) -> f64 {
        self.a[r * self.cols + self.p + q]
    }

    /// The first `p` unknowns from a transformed right-hand side `b` (see
    /// [`PartialLu::apply`]) and the remaining unknowns `x_rest`:
    /// `U x = b_top − B x_rest`.
    pub fn solve_top(&self, b: &[f64], x_rest: &[f64], out: &mut [f64]) {
        by_cols!(self.cols, upper_solve, upper_solve_dyn(self, b, x_rest, out))
    }

    /// `y` with `y U = c` (a row vector against the upper factor), by rows
    /// of `U`: `y_k = v_k / U_kk`, then `v_q −= y_k U_kq` for `q > k`.
    pub fn left_solve(&self, c: &[f64], y: &mut [f64]) {
        let cols = self.cols;
        let p = self.p;
        y[..p].copy_from_slice(&c[..p]);
        for k in 0..p {
            let row = &self.a[k * cols..k * cols + p];
            let yk = y[k] / row[k];
            y[k] = yk;
            for (yq, u) in y[k + 1..p].iter_mut().zip(&row[k + 1..]) {
                *yq -= yk * u;
            }
        }
    }

    /// `out_q = Σ_r y_r B_rq` over the first `y.len()` rows of the
    /// eliminated block `B` (columns `p …`), by rows.
    pub fn left_times_rest(&self, y: &[f64], out: &mut [f64]) {
        let cols = self.cols;
        let p = self.p;
        out.iter_mut().for_each(|v| *v = 0.0);
        for (r, yr) in y.iter().enumerate() {
            let row = &self.a[r * cols + p..(r + 1) * cols];
            for (o, b) in out.iter_mut().zip(row) {
                *o += yr * b;
            }
        }
    }
}

/// The collocation Jacobian at one orbit, condensed interval by interval.
#[derive(Clone, Debug)]
pub(crate) struct Condensed {
    n: usize,
    m: usize,
    ntst: usize,
    blocks: Vec<PartialLu>,
}

/// `u(z)` and `u'(z)` (in `τ`) at the collocation points of interval `j`,
/// written into `x`, `dx` (`m n` numbers each).
#[inline]
fn interval_values(o: &Orbit, s: &Scheme, j: usize, x: &mut [f64], dx: &mut [f64]) {
    let n = o.n;
    let m = s.m;
    let h = o.mesh[j + 1] - o.mesh[j];
    x.iter_mut().for_each(|v| *v = 0.0);
    dx.iter_mut().for_each(|v| *v = 0.0);
    let nodes = o.nodes();
    for i in 0..=m {
        let idx = j * m + i;
        // the closing node is u_0 plus the rotation
        let (idx, wrap) = if idx >= nodes { (idx - nodes, true) } else { (idx, false) };
        let v = &o.u[idx * n..(idx + 1) * n];
        for k in 0..m {
            let l = s.lag[k][i];
            let d = s.dlag[k][i] / h;
            let (xk, dxk) = (&mut x[k * n..(k + 1) * n], &mut dx[k * n..(k + 1) * n]);
            for ((xa, da), va) in xk.iter_mut().zip(dxk.iter_mut()).zip(v) {
                *xa += l * va;
                *da += d * va;
            }
            if wrap {
                for ((xa, da), ra) in xk.iter_mut().zip(dxk.iter_mut()).zip(&o.rotation) {
                    *xa += l * ra;
                    *da += d * ra;
                }
            }
        }
    }
}

/// The residual `F(X)` of the collocation system (collocation rows, phase
/// row, last row), `u_old` of the phase condition in `phase`.
pub(crate) fn residual<P: Problem>(problem: &P, o: &Orbit, s: &Scheme, phase: &PhaseRef, last: &LastRow<'_>) -> Result<Vec<f64>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let n = o.n;
    let m = s.m;
    let nu = o.u.len();
    let nd = problem.dim();
    let mut f = vec![0.0; nu + 2];
    let mut x = vec![0.0; m * n];
    let mut dx = vec![0.0; m * n];
    let mut ph = 0.0;
    for j in 0..o.ntst {
        interval_values(o, s, j, &mut x, &mut dx);
        let h = o.mesh[j + 1] - o.mesh[j];
        for k in 0..m {
            let row = (j * m + k) * n;
            let xo = OVector::<f64, P::N>::from_iterator_generic(nd, U1, x[k * n..(k + 1) * n].iter().copied());
            let fv = problem.residual(&xo, o.p);
            let w = h * s.gw[k];
            for a in 0..n {
                if !fv[a].is_finite() {
                    return Err(ContinuationError::NonFinite { context: "vector field on the orbit" });
                }
                f[row + a] = dx[k * n + a] - o.period * fv[a];
                ph += w * (x[k * n + a] - phase.x[row + a]) * phase.dx[row + a];
            }
        }
    }
    f[nu] = ph;
    f[nu + 1] = last_row_value(o, last);
    Ok(f)
}

/// The last row's residual: `⟨X − X_pred, t₀⟩_W` or `p − p_fixed`.
fn last_row_value(o: &Orbit, last: &LastRow<'_>) -> f64 {
    let nu = o.u.len();
    match last {
        LastRow::Arclength { pred, tangent, weights } => {
            let mut v = 0.0;
            for i in 0..nu {
                v += weights[i] * (o.u[i] - pred[i]) * tangent[i];
            }
            v += weights[nu] * (o.period - pred[nu]) * tangent[nu];
            v + weights[nu + 1] * (o.p - pred[nu + 1]) * tangent[nu + 1]
        }
        LastRow::FixedP(p) => o.p - p,
    }
}

/// The two border rows (phase, last) of the Jacobian as dense vectors over `X`.
pub(crate) fn border_rows(o: &Orbit, s: &Scheme, phase: &PhaseRef, last: &LastRow<'_>) -> [Vec<f64>; 2] {
    let n = o.n;
    let m = s.m;
    let nu = o.u.len();
    let nodes = o.nodes();
    let mut ph = vec![0.0; nu + 2];
    for j in 0..o.ntst {
        let h = o.mesh[j + 1] - o.mesh[j];
        for i in 0..=m {
            let idx = j * m + i;
            let c0 = if idx >= nodes { (idx - nodes) * n } else { idx * n };
            for k in 0..m {
                let wl = h * s.gw[k] * s.lag[k][i];
                let row = (j * m + k) * n;
                for a in 0..n {
                    ph[c0 + a] += wl * phase.dx[row + a];
                }
            }
        }
    }
    let lr = match last {
        LastRow::Arclength { tangent, weights, .. } => weights.iter().zip(tangent.iter()).map(|(w, t)| w * t).collect(),
        LastRow::FixedP(_) => {
            let mut v = vec![0.0; nu + 2];
            v[nu + 1] = 1.0;
            v
        }
    };
    [ph, lr]
}

impl Condensed {
    /// Linearise the vector field at every collocation point of `o`
    /// ([`Problem::linearize`]: `f`, `f_x`, `f_p`), build each interval's
    /// Jacobian block and condense it.
    pub fn at<P: Problem>(problem: &P, o: &Orbit, s: &Scheme) -> Result<Self>
    where
        DefaultAllocator: DimAllocator<P::N>,
    {
        Ok(Self::build(problem, o, s, None)?.0)
    }

    /// [`Condensed::at`] together with the residual [`residual`]`(o, phase,
    /// last)`, its collocation rows `u' − T f` from the linearisations' `f`
    /// (one pass of the vector field instead of two where both are needed).
    pub fn with_residual<P: Problem>(problem: &P, o: &Orbit, s: &Scheme, phase: &PhaseRef, last: &LastRow<'_>) -> Result<(Self, Vec<f64>)>
    where
        DefaultAllocator: DimAllocator<P::N>,
    {
        let (c, f) = Self::build(problem, o, s, Some((phase, last)))?;
        Ok((c, f.unwrap_or_default()))
    }

    fn build<P: Problem>(problem: &P, o: &Orbit, s: &Scheme, res: Option<(&PhaseRef, &LastRow<'_>)>) -> Result<(Self, Option<Vec<f64>>)>
    where
        DefaultAllocator: DimAllocator<P::N>,
    {
        let n = o.n;
        let nu = o.u.len();
        let mut f = res.map(|_| vec![0.0; nu + 2]);
        let mut ph = 0.0;
        let m = s.m;
        let nd = problem.dim();
        let cols = (m + 1) * n + 2;
        let rows = m * n;
        let pi = (m - 1) * n;
        let t = o.period;
        let mut x = vec![0.0; m * n];
        let mut dx = vec![0.0; m * n];
        // −T f_x, row-major
        let mut tfx = vec![0.0; n * n];
        let mut blocks = Vec::with_capacity(o.ntst);
        for j in 0..o.ntst {
            interval_values(o, s, j, &mut x, &mut dx);
            let h = o.mesh[j + 1] - o.mesh[j];
            let mut a = vec![0.0; rows * cols];
            for k in 0..m {
                let xo = OVector::<f64, P::N>::from_iterator_generic(nd, U1, x[k * n..(k + 1) * n].iter().copied());
                let lin = problem.linearize(&xo, o.p);
                if !lin.is_finite() {
                    return Err(ContinuationError::NonFinite { context: "vector field on the orbit" });
                }
                for r in 0..n {
                    for b in 0..n {
                        tfx[r * n + b] = -t * lin.fx[(r, b)];
                    }
                }
                for i in 0..=m {
                    // column of node (j, i): interior nodes first, then u_j, u_{j+1}
                    let c0 = match i {
                        0 => pi,
                        i if i == m => pi + n,
                        i => (i - 1) * n,
                    };
                    let l = s.lag[k][i];
                    let d = s.dlag[k][i] / h;
                    for (r, fr) in tfx.chunks_exact(n).enumerate() {
                        let row = &mut a[(k * n + r) * cols + c0..(k * n + r) * cols + c0 + n];
                        for (x, f) in row.iter_mut().zip(fr) {
                            *x = l * f;
                        }
                        row[r] += d;
                    }
                }
                for r in 0..n {
                    let row = &mut a[(k * n + r) * cols..(k * n + r + 1) * cols];
                    row[(m + 1) * n] = -lin.f[r];
                    row[(m + 1) * n + 1] = -t * lin.fp[r];
                }
                if let (Some(f), Some((phase, _))) = (f.as_mut(), res) {
                    let row = (j * m + k) * n;
                    let w = h * s.gw[k];
                    for a in 0..n {
                        f[row + a] = dx[k * n + a] - t * lin.f[a];
                        ph += w * (x[k * n + a] - phase.x[row + a]) * phase.dx[row + a];
                    }
                }
            }
            blocks.push(PartialLu::new(a, rows, cols, pi, "collocation block (condensation)")?);
        }
        if let (Some(f), Some((_, last))) = (f.as_mut(), res) {
            f[nu] = ph;
            f[nu + 1] = last_row_value(o, last);
        }
        Ok((Condensed { n, m, ntst: o.ntst, blocks }, f))
    }

    /// `true` if this Jacobian belongs to an orbit with `o`'s discretisation.
    pub fn fits(&self, o: &Orbit) -> bool {
        self.n == o.n && self.m == o.ncol && self.ntst == o.ntst
    }

    /// `Y_j = −C_j⁻¹ A_j` of interval `j` (the discrete variational
    /// equation's transfer matrix) into `y` (row-major `n × n`); `c` (`n²`),
    /// `col` and `out` (`n`) are scratch buffers reused across calls.
    fn transfer_into(&self, j: usize, c: &mut Vec<f64>, col: &mut [f64], out: &mut [f64], y: &mut [f64]) -> Result<()> {
        let n = self.n;
        let r0 = (self.m - 1) * n;
        let blk = &self.blocks[j];
        c.resize(n * n, 0.0);
        for r in 0..n {
            for q in 0..n {
                c[r * n + q] = blk.rest(r0 + r, n + q);
            }
        }
        let lu = PartialLu::new(std::mem::take(c), n, n, n, "reduced collocation block C_j")?;
        for b in 0..n {
            for r in 0..n {
                col[r] = -blk.rest(r0 + r, b);
            }
            lu.apply(col);
            lu.solve_top(col, &[], out);
            for r in 0..n {
                y[r * n + b] = out[r];
            }
        }
        *c = lu.a;
        Ok(())
    }

    /// The transfer matrices `Y_j = −C_j⁻¹ A_j`, `j = 0 … NTST−1`.
    pub fn transfer_matrices(&self) -> Result<Vec<DMatrix<f64>>> {
        let n = self.n;
        let (mut c, mut col, mut out) = (Vec::new(), vec![0.0; n], vec![0.0; n]);
        let mut y = vec![0.0; n * n];
        (0..self.ntst)
            .map(|j| {
                self.transfer_into(j, &mut c, &mut col, &mut out, &mut y)?;
                Ok(DMatrix::from_row_slice(n, n, &y))
            })
            .collect()
    }

    /// Floquet multipliers' matrix: `M = Y_{NTST−1} ⋯ Y_0`, `Y_j = −C_j⁻¹ A_j`
    /// (the buffers reused across intervals).
    pub fn monodromy(&self) -> Result<DMatrix<f64>> {
        let n = self.n;
        // row-major n × n: the product so far, Y_j, and the next product
        let mut mono = vec![0.0; n * n];
        (0..n).for_each(|i| mono[i * n + i] = 1.0);
        let mut y = vec![0.0; n * n];
        let mut next = vec![0.0; n * n];
        let (mut c, mut col, mut out) = (Vec::new(), vec![0.0; n], vec![0.0; n]);
        for j in 0..self.ntst {
            self.transfer_into(j, &mut c, &mut col, &mut out, &mut y)?;
            for r in 0..n {
                for q in 0..n {
                    next[r * n + q] = (0..n).map(|k| y[r * n + k] * mono[k * n + q]).sum();
                }
            }
            std::mem::swap(&mut mono, &mut next);
        }
        Ok(DMatrix::from_row_slice(n, n, &mono))
    }
}

/// The whole Newton matrix (condensed collocation blocks and two border
/// rows), factorised for repeated solves.
#[derive(Clone, Debug)]
pub(crate) struct Solver {
    pub cond: Arc<Condensed>,
    /// The border rows it was factorised with (phase, last).
    pub rows: [Vec<f64>; 2],
    /// Per interval and border row: `y` with `y U_j = c_interior` (`(m−1) n` each).
    ys: [Vec<f64>; 2],
    /// Reduction steps `k = 1..NTST` (index `k − 1`): `2n × (3n + 2)` blocks.
    steps: Vec<PartialLu>,
    /// Per step and border row: `z` with `z U_k = b_{u_k}` (`n` each).
    zs: [Vec<f64>; 2],
    /// The final `(n + 2)²` system in `(u_0, T, p)`.
    last: PartialLu,
}

impl Solver {
    /// Factorise with the border rows `rows` (dense over `X`, see [`border_rows`]).
    pub fn new(cond: Arc<Condensed>, rows: &[Vec<f64>; 2]) -> Result<Self> {
        let n = cond.n;
        let m = cond.m;
        let nt = cond.ntst;
        let pi = (m - 1) * n;
        let nr = nt * n + 2;
        let nu = nt * m * n;
        // 1. border rows over the reduced unknowns (u_0..u_{N-1}, T, p)
        let mut ys = [vec![0.0; nt * pi], vec![0.0; nt * pi]];
        let mut red = [vec![0.0; nr], vec![0.0; nr]];
        // a border row against the eliminated columns of one block
        let mut yb = vec![0.0; 2 * n + 2];
        for (b, c) in rows.iter().enumerate() {
            let rb = &mut red[b];
            rb[nt * n] = c[nu];
            rb[nt * n + 1] = c[nu + 1];
            for j in 0..nt {
                let x0 = j * m * n;
                for a in 0..n {
                    rb[j * n + a] += c[x0 + a];
                }
                if pi == 0 {
                    continue;
                }
                let blk = &cond.blocks[j];
                let y = &mut ys[b][j * pi..(j + 1) * pi];
                blk.left_solve(&c[x0 + n..x0 + m * n], y);
                blk.left_times_rest(y, &mut yb);
                let j1 = (j + 1) % nt;
                for (q, &v) in yb.iter().enumerate() {
                    let idx = if q < n {
                        j * n + q
                    } else if q < 2 * n {
                        j1 * n + q - n
                    } else {
                        nt * n + q - 2 * n
                    };
                    rb[idx] -= v;
                }
            }
        }
        // 2. reduction of u_1..u_{N-1}
        let w = 3 * n + 2;
        let beta = |q: usize| if q < n { q } else { nt * n + q - n };
        // carry: n rows × [u_k (n) | β (n + 2)]
        let mut carry = vec![0.0; n * (2 * n + 2)];
        {
            let b0 = &cond.blocks[0];
            for r in 0..n {
                for q in 0..n {
                    carry[r * (2 * n + 2) + q] = b0.rest(pi + r, n + q);
                    carry[r * (2 * n + 2) + n + q] = b0.rest(pi + r, q);
                }
                carry[r * (2 * n + 2) + 2 * n] = b0.rest(pi + r, 2 * n);
                carry[r * (2 * n + 2) + 2 * n + 1] = b0.rest(pi + r, 2 * n + 1);
            }
        }
        let mut steps = Vec::with_capacity(nt.saturating_sub(1));
        let mut zs = [vec![0.0; nt * n], vec![0.0; nt * n]];
        for k in 1..nt {
            let bk = &cond.blocks[k];
            let mut s = vec![0.0; 2 * n * w];
            for r in 0..n {
                let row = &mut s[r * w..(r + 1) * w];
                row[..n].copy_from_slice(&carry[r * (2 * n + 2)..r * (2 * n + 2) + n]);
                row[2 * n..].copy_from_slice(&carry[r * (2 * n + 2) + n..(r + 1) * (2 * n + 2)]);
                let row = &mut s[(n + r) * w..(n + r + 1) * w];
                for q in 0..n {
                    row[q] = bk.rest(pi + r, q);
                    let cq = bk.rest(pi + r, n + q);
                    if k + 1 < nt {
                        row[n + q] = cq;
                    } else {
                        row[2 * n + q] += cq;
                    }
                }
                row[3 * n] = bk.rest(pi + r, 2 * n);
                row[3 * n + 1] = bk.rest(pi + r, 2 * n + 1);
            }
            let lu = PartialLu::new(s, 2 * n, w, n, "mesh-point reduction of the collocation system")?;
            for r in 0..n {
                for q in 0..2 * n + 2 {
                    carry[r * (2 * n + 2) + q] = lu.rest(n + r, q);
                }
            }
            for b in 0..2 {
                let z = &mut zs[b][k * n..(k + 1) * n];
                lu.left_solve(&red[b][k * n..(k + 1) * n], z);
                lu.left_times_rest(z, &mut yb);
                let rb = &mut red[b];
                for (q, &v) in yb.iter().enumerate() {
                    if q < n {
                        if k + 1 < nt {
                            rb[(k + 1) * n + q] -= v;
                        }
                    } else {
                        rb[beta(q - n)] -= v;
                    }
                }
            }
            steps.push(lu);
        }
        // 3. the final system in β = (u_0, T, p)
        let nb = n + 2;
        let mut f = vec![0.0; nb * nb];
        for r in 0..n {
            f[r * nb..(r + 1) * nb].copy_from_slice(&carry[r * (2 * n + 2) + n..(r + 1) * (2 * n + 2)]);
        }
        for b in 0..2 {
            for q in 0..nb {
                f[(n + b) * nb + q] = red[b][beta(q)];
            }
        }
        let last = PartialLu::new(f, nb, nb, nb, "reduced collocation system in (u_0, T, p)")?;
        Ok(Solver { cond, rows: rows.clone(), ys, steps, zs, last })
    }

    /// Solve `J x = b`; an error if the solution is not finite.
    pub fn solve(&self, rhs: &[f64]) -> Result<Vec<f64>> {
        let c = &*self.cond;
        let n = c.n;
        let m = c.m;
        let nt = c.ntst;
        let pi = (m - 1) * n;
        let nu = nt * m * n;
        let mut b = rhs[..nu].to_vec();
        let mut beta = [rhs[nu], rhs[nu + 1]];
        for j in 0..nt {
            let bj = &mut b[j * m * n..(j + 1) * m * n];
            c.blocks[j].apply(bj);
            for (k, bk) in beta.iter_mut().enumerate() {
                let y = &self.ys[k][j * pi..(j + 1) * pi];
                *bk -= y.iter().zip(&bj[..pi]).map(|(a, b)| a * b).sum::<f64>();
            }
        }
        // forward over the mesh points
        let mut s = vec![0.0; 2 * n];
        let mut ts = vec![0.0; nt * n];
        s[..n].copy_from_slice(&b[pi..m * n]);
        for k in 1..nt {
            s[n..].copy_from_slice(&b[k * m * n + pi..(k + 1) * m * n]);
            let lu = &self.steps[k - 1];
            lu.apply(&mut s);
            ts[k * n..(k + 1) * n].copy_from_slice(&s[..n]);
            for (i, bk) in beta.iter_mut().enumerate() {
                let z = &self.zs[i][k * n..(k + 1) * n];
                *bk -= z.iter().zip(&s[..n]).map(|(a, b)| a * b).sum::<f64>();
            }
            s.copy_within(n..2 * n, 0);
        }
        let nb = n + 2;
        let mut g = vec![0.0; nb];
        g[..n].copy_from_slice(&s[..n]);
        g[n] = beta[0];
        g[n + 1] = beta[1];
        self.last.apply(&mut g);
        let mut bsol = vec![0.0; nb];
        self.last.solve_top(&g, &[], &mut bsol);
        // back over the mesh points: u[k], k = 0..=N (u_N = u_0)
        let mut u = vec![0.0; (nt + 1) * n];
        u[..n].copy_from_slice(&bsol[..n]);
        u[nt * n..].copy_from_slice(&bsol[..n]);
        let mut rest = vec![0.0; 2 * n + 2];
        let mut out = vec![0.0; n.max(pi)];
        for k in (1..nt).rev() {
            rest[..n].copy_from_slice(&u[(k + 1) * n..(k + 2) * n]);
            rest[n..].copy_from_slice(&bsol);
            self.steps[k - 1].solve_top(&ts[k * n..(k + 1) * n], &rest, &mut out[..n]);
            u[k * n..(k + 1) * n].copy_from_slice(&out[..n]);
        }
        let mut x = vec![0.0; nu + 2];
        for j in 0..nt {
            let x0 = j * m * n;
            x[x0..x0 + n].copy_from_slice(&u[j * n..(j + 1) * n]);
            if pi > 0 {
                rest[..2 * n].copy_from_slice(&u[j * n..(j + 2) * n]);
                rest[2 * n] = bsol[n];
                rest[2 * n + 1] = bsol[n + 1];
                c.blocks[j].solve_top(&b[x0..x0 + m * n], &rest, &mut out[..pi]);
                x[x0 + n..x0 + m * n].copy_from_slice(&out[..pi]);
            }
        }
        x[nu] = bsol[n];
        x[nu + 1] = bsol[n + 1];
        if x.iter().any(|v| !v.is_finite()) {
            return Err(singular("collocation Jacobian"));
        }
        Ok(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuation::DualScalar;
    use nalgebra::{allocator::Allocator, Const};

    /// x' = p x − y + x y², y' = x + p y − z x, z' = x y − 2 z + p (a 3-D field with f_p ≠ 0).
    struct Field;
    impl Problem for Field {
        type N = Const<3>;
        fn dim(&self) -> Const<3> {
            Const::<3>
        }
        fn residual<D: DualScalar>(&self, x: &OVector<D, Const<3>>, p: D) -> OVector<D, Const<3>>
        where
            DefaultAllocator: Allocator<Const<3>>,
        {
            OVector::<D, Const<3>>::new(p * x[0] - x[1] + x[0] * x[1] * x[1], x[0] + p * x[1] - x[2] * x[0], x[0] * x[1] - x[2] * 2.0 + p)
        }
    }

    /// `J v` by the definition of the collocation Jacobian (dense, row by row).
    fn jv(o: &Orbit, s: &Scheme, rows: &[Vec<f64>; 2], v: &[f64]) -> Vec<f64> {
        let n = o.n;
        let m = s.m;
        let nu = o.u.len();
        let mut out = vec![0.0; nu + 2];
        let vo = Orbit { u: v[..nu].to_vec(), rotation: vec![0.0; n], ..o.clone() };
        let mut x = vec![0.0; m * n];
        let mut dx = vec![0.0; m * n];
        let mut vx = vec![0.0; m * n];
        let mut vdx = vec![0.0; m * n];
        for j in 0..o.ntst {
            interval_values(o, s, j, &mut x, &mut dx);
            interval_values(&vo, s, j, &mut vx, &mut vdx);
            for k in 0..m {
                let xo = OVector::<f64, Const<3>>::from_iterator(x[k * n..(k + 1) * n].iter().copied());
                let lin = Field.linearize(&xo, o.p);
                for a in 0..n {
                    let mut r = vdx[k * n + a] - v[nu] * lin.f[a] - o.period * lin.fp[a] * v[nu + 1];
                    for b in 0..n {
                        r -= o.period * lin.fx[(a, b)] * vx[k * n + b];
                    }
                    out[(j * m + k) * n + a] = r;
                }
            }
        }
        for (b, row) in rows.iter().enumerate() {
            out[nu + b] = row.iter().zip(v).map(|(a, b)| a * b).sum();
        }
        out
    }

    #[test]
    fn condensed_solve_matches_the_collocation_matrix() {
        let n = 3;
        // NCOL 4, 1, 3: block widths 17, 8, 14 (fixed-size rows); NCOL 5: 20
        // (the flat-slice path of `by_cols!`)
        for (ntst, m) in [(5usize, 4usize), (4, 1), (3, 3), (3, 5)] {
            let s = Scheme::new(m);
            let nu = ntst * m * n;
            let mut seed = 7u64;
            let mut rnd = || {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
            };
            let mesh: Vec<f64> = (0..=ntst).map(|j| (j as f64 / ntst as f64).powf(1.2)).collect();
            let u: Vec<f64> = (0..nu).map(|_| rnd()).collect();
            let o = Orbit { n, ntst, ncol: m, mesh, u, period: 1.7, p: 0.3, rotation: vec![0.5, 0.0, 0.0] };
            let phase = PhaseRef { x: (0..ntst * m * n).map(|_| rnd()).collect(), dx: (0..ntst * m * n).map(|_| rnd()).collect() };
            let tangent: Vec<f64> = (0..nu + 2).map(|_| rnd()).collect();
            let weights: Vec<f64> = (0..nu + 2).map(|_| 0.5 + rnd()).collect();
            let pred = vec![0.0; nu + 2];
            let last = LastRow::Arclength { pred: &pred, tangent: &tangent, weights: &weights };
            let rows = border_rows(&o, &s, &phase, &last);
            let solver = Solver::new(Arc::new(Condensed::at(&Field, &o, &s).unwrap()), &rows).unwrap();
            let b: Vec<f64> = (0..nu + 2).map(|_| rnd()).collect();
            let x = solver.solve(&b).unwrap();
            let r = jv(&o, &s, &rows, &x);
            let err = r.iter().zip(&b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(err < 1e-10, "ntst {ntst} ncol {m}: |J x - b| = {err}");
            // The monodromy of the reduced blocks against the product of the
            // full per-interval transfer matrices (one n NCOL LU each).
            let mono = solver.cond.monodromy().unwrap();
            let tfx = super::super::collocation::tfx_at(&Field, &o, &s).unwrap();
            let blocks = super::super::floquet::transfer_blocks(&o, &s, &tfx).unwrap();
            let reference = super::super::floquet::monodromy(n, m, &blocks);
            let scale = reference.amax();
            assert!((mono - &reference).amax() < 1e-12 * scale, "ntst {ntst} ncol {m}: monodromy");
        }
    }
}
