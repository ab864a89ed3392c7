//! The minimally augmented systems whose solution sets are the curves of
//! codimension-one points, as one-parameter [`Problem`]s in `p2`.

use super::super::error::{ContinuationError, Result};
use super::super::problem::{DimAllocator, DualScalar, Problem};
use super::super::derivatives::Linearization;
use super::dense::{bordered_left, bordered_left_complex, bordered_sigma, bordered_sigma_complex, head, value_and_jacobian};
use super::problem2::Problem2;
use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DVector, DefaultAllocator, Dim, Dyn, OVector};
use num_dual::{Dual64, HyperDual64};
use std::cell::RefCell;

/// Which codimension-one point a curve is made of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CurveKind {
    /// Folds (limit points): `f = 0`, `σ(x, p1, p2) = 0` with `σ` the bordered
    /// test function of `f_x`.
    Fold,
    /// Andronov–Hopf points: `f = 0`, `σ(x, ω, p1, p2) = 0` (complex) with `σ`
    /// the bordered test function of `f_x − iωI`.
    Hopf,
    /// Symmetry-breaking branch points of a symmetric problem: the state kept
    /// in the invariant subspace, `σ = 0` for the block of `f_x` acting on the
    /// complementary (symmetry-breaking) coordinates.
    SymmetricBranchPoint,
}

impl CurveKind {
    /// `"fold"`, `"hopf"` or `"pitchfork"`.
    pub fn name(self) -> &'static str {
        match self {
            CurveKind::Fold => "fold",
            CurveKind::Hopf => "hopf",
            CurveKind::SymmetricBranchPoint => "pitchfork",
        }
    }
}

/// Bordering vectors `b = br + i bi`, `c = cr + i ci` of the test function.
#[derive(Clone, Debug)]
pub(crate) struct Borders {
    pub br: Vec<f64>,
    pub bi: Vec<f64>,
    pub cr: Vec<f64>,
    pub ci: Vec<f64>,
}

impl Borders {
    fn generic(m: usize) -> Self {
        // not orthogonal to any coordinate vector, not a symmetric pattern
        let v: Vec<f64> = (0..m).map(|i| 1.0 / (1.0 + i as f64)).collect();
        let nrm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        let r: Vec<f64> = v.iter().map(|a| a / nrm).collect();
        Borders { br: r.clone(), bi: vec![0.0; m], cr: r, ci: vec![0.0; m] }
    }
}

/// The augmented system of one [`CurveKind`] for a [`Problem2`]: a
/// one-parameter [`Problem`] (state `z`, parameter `p2`) that the
/// pseudo-arclength engine continues.
///
/// * [`CurveKind::Fold`]: `z = (x, p1)`, `G = (f(x, p1, p2), σ)`,
///   `[[f_x, b], [cᵀ, 0]] (v, σ) = (0, 1)`;
/// * [`CurveKind::Hopf`]: `z = (x, ω, p1)`, `G = (f, Re σ, Im σ)`,
///   `[[f_x − iωI, b], [cᴴ, 0]] (v, σ) = (0, 1)`;
/// * [`CurveKind::SymmetricBranchPoint`]: `z = (x_S, p1)` with `x_S` the
///   coordinates `sym` (the others zero), `G = (f_S, σ_A)` with `σ_A` the
///   bordered test function of the block `(f_x)_{AA}` on the coordinates `anti`.
///
/// `σ` vanishes exactly where the bordered block is singular (Govaerts;
/// BifurcationKit.jl's minimally augmented formulation). The residual is
/// generic in the dual scalar (`f_x` by nested dual numbers `Dual<D>`, the
/// bordered solve in `D`); the engine's Jacobian is the closed form
/// `σ_z = −wᴴ (A_z) v` ([`Problem::linearize`], see `closed_form`), which
/// agrees with dual sweeps through the residual to round-off. The borders are refreshed at each accepted point to
/// the current null vectors ([`CurveSystem::refresh_borders`]); that changes
/// `σ` but not its zero set.
pub struct CurveSystem<'a, P: Problem2> {
    problem: &'a P,
    kind: CurveKind,
    sym: Vec<usize>,
    anti: Vec<usize>,
    borders: RefCell<Borders>,
    /// The (unnormalised) null vectors `(v, w)` of the last closed-form
    /// Jacobian of a Hopf system, with its point `(z, p2)`: the engine's last
    /// Jacobian of a step is at the accepted point, where the driver then
    /// refreshes the borders from the same vectors.
    null_cache: RefCell<Option<NullCache>>,
}

/// See [`CurveSystem`]'s `null_cache`.
#[derive(Clone, Debug)]
struct NullCache {
    z: Vec<f64>,
    p2: f64,
    raw: (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>),
}

/// Null vectors and test value of the bordered block at a point (in `f64`).
#[derive(Clone, Debug)]
pub(crate) struct NullData {
    /// Right null vector (real and imaginary parts; imaginary zero for real curves), unit norm.
    pub vr: Vec<f64>,
    pub vi: Vec<f64>,
    /// Left null vector, unit norm.
    pub wr: Vec<f64>,
    pub wi: Vec<f64>,
}

impl<'a, P: Problem2> CurveSystem<'a, P>
where
    DefaultAllocator: Allocator<P::N>,
{
    /// Fold or Hopf system of `problem` (state in all coordinates).
    pub fn new(problem: &'a P, kind: CurveKind) -> Result<Self> {
        let n = problem.dim().value();
        if n == 0 {
            return Err(ContinuationError::DimensionMismatch { expected: 1, got: 0 });
        }
        if kind == CurveKind::SymmetricBranchPoint {
            return Err(ContinuationError::InvalidSettings {
                field: "kind",
                reason: "a symmetric branch-point curve needs its coordinate split: use CurveSystem::symmetric".into(),
            });
        }
        let all: Vec<usize> = (0..n).collect();
        let m = n;
        Ok(CurveSystem { problem, kind, sym: all.clone(), anti: all, borders: RefCell::new(Borders::generic(m)), null_cache: RefCell::new(None) })
    }

    /// Branch-point system of a problem with a symmetry that acts diagonally
    /// in the coordinates: `sym` spans the invariant (symmetric) subspace,
    /// where the continued state lives, and `anti` the symmetry-breaking
    /// coordinates. Requires `f_A(x_S) = 0` and `(f_x)_{SA} = (f_x)_{AS} = 0`
    /// on the invariant subspace (checked by the caller's tests, not here).
    pub fn symmetric(problem: &'a P, sym: Vec<usize>, anti: Vec<usize>) -> Result<Self> {
        let n = problem.dim().value();
        let mut seen = vec![false; n];
        for &i in sym.iter().chain(anti.iter()) {
            if i >= n || seen[i] {
                return Err(ContinuationError::InvalidSettings {
                    field: "sym/anti",
                    reason: format!("coordinate indices must be distinct and < {n}"),
                });
            }
            seen[i] = true;
        }
        if sym.is_empty() || anti.is_empty() {
            return Err(ContinuationError::InvalidSettings { field: "sym/anti", reason: "both must be non-empty".into() });
        }
        let m = anti.len();
        Ok(CurveSystem { problem, kind: CurveKind::SymmetricBranchPoint, sym, anti, borders: RefCell::new(Borders::generic(m)), null_cache: RefCell::new(None) })
    }

    /// The curve kind.
    pub fn kind(&self) -> CurveKind {
        self.kind
    }

    /// The two-parameter problem.
    pub fn problem(&self) -> &'a P {
        self.problem
    }

    /// Length of `z`.
    pub fn len(&self) -> usize {
        match self.kind {
            CurveKind::Fold => self.n() + 1,
            CurveKind::Hopf => self.n() + 2,
            CurveKind::SymmetricBranchPoint => self.sym.len() + 1,
        }
    }

    /// Always `false` (the state has at least two entries).
    pub fn is_empty(&self) -> bool {
        false
    }

    fn n(&self) -> usize {
        self.problem.dim().value()
    }

    /// `z` for a state `x`, `p1` and (Hopf) `omega`.
    pub fn pack(&self, x: &OVector<f64, P::N>, p1: f64, omega: f64) -> DVector<f64> {
        let mut z: Vec<f64> = match self.kind {
            CurveKind::SymmetricBranchPoint => self.sym.iter().map(|&i| x[i]).collect(),
            _ => x.iter().copied().collect(),
        };
        if self.kind == CurveKind::Hopf {
            z.push(omega);
        }
        z.push(p1);
        DVector::from_vec(z)
    }

    /// `(x, p1, omega)` of `z` (`omega = 0` off Hopf curves).
    pub fn unpack<D: DualScalar>(&self, z: &[D]) -> (OVector<D, P::N>, D, D) {
        let nd = self.problem.dim();
        let n = self.n();
        match self.kind {
            CurveKind::Fold => (head(nd, &z[..n]), z[n], D::zero()),
            CurveKind::Hopf => (head(nd, &z[..n]), z[n + 1], z[n]),
            CurveKind::SymmetricBranchPoint => {
                let mut x = vec![D::zero(); n];
                for (k, &i) in self.sym.iter().enumerate() {
                    x[i] = z[k];
                }
                (head(nd, &x), z[self.sym.len()], D::zero())
            }
        }
    }

    /// The block of `f_x` (row-major) whose singularity the curve tracks.
    fn block<D: DualScalar>(&self, jac: &[D]) -> Vec<D> {
        let n = self.n();
        let m = self.anti.len();
        let mut a = vec![D::zero(); m * m];
        for (r, &i) in self.anti.iter().enumerate() {
            for (c, &j) in self.anti.iter().enumerate() {
                a[r * m + c] = jac[i * n + j];
            }
        }
        a
    }

    /// `f` and `f_x` (row-major `n × n`) at a (dual) point: from the
    /// problem's [`Problem2::jacobian2`] where it has one (then also its
    /// whole `J = [f_x | f_{p1} | f_{p2}]`), `n` nested-dual passes of the
    /// residual otherwise.
    #[allow(clippy::type_complexity)]
    fn field_jacobian<D: DualScalar>(&self, x: &OVector<D, P::N>, p1: D, p2: D) -> (OVector<D, P::N>, Vec<D>, Option<Vec<D>>) {
        match self.problem.jacobian2(x, p1, p2) {
            Some((f, j)) => {
                let n = self.n();
                let fx = (0..n).flat_map(|i| j[i * (n + 2)..i * (n + 2) + n].iter().copied()).collect();
                (f, fx, Some(j))
            }
            None => {
                let (f, fx) = value_and_jacobian(self.problem, x, p1, p2);
                (f, fx, None)
            }
        }
    }

    /// `d/dε J(x + ε v, p1, p2)` (row-major `n × (n + 2)`, `J` of
    /// [`Problem2::jacobian2`]): the columns `(f_x)_ζ v`, one `Dual64` pass;
    /// `None` if the problem has no `jacobian2`.
    fn jacobian_along(&self, x: &OVector<f64, P::N>, p1: f64, p2: f64, v: &[f64]) -> Option<Vec<f64>> {
        let mut xd: OVector<Dual64, P::N> = x.map(Dual64::from_re);
        for (xi, &vi) in xd.iter_mut().zip(v) {
            xi.eps = vi;
        }
        let (_, j) = self.problem.jacobian2(&xd, Dual64::from_re(p1), Dual64::from_re(p2))?;
        Some(j.iter().map(|d| d.eps).collect())
    }

    /// `G(z, p2)` in any dual scalar; `None` where the bordered matrix is singular.
    fn augmented<D: DualScalar>(&self, z: &[D], p2: D) -> Option<Vec<D>> {
        let (x, p1, omega) = self.unpack(z);
        let (f, jac, _) = self.field_jacobian(&x, p1, p2);
        let a = self.block(&jac);
        let m = self.anti.len();
        let b = self.borders.borrow();
        let mut out: Vec<D> = match self.kind {
            CurveKind::SymmetricBranchPoint => self.sym.iter().map(|&i| f[i]).collect(),
            _ => f.iter().copied().collect(),
        };
        match self.kind {
            CurveKind::Hopf => {
                let (_, _, sr, si) = bordered_sigma_complex(&a, omega, &b.br, &b.bi, &b.cr, &b.ci, m)?;
                out.push(sr);
                out.push(si);
            }
            _ => {
                let (_, s) = bordered_sigma(&a, &b.br, &b.cr, m)?;
                out.push(s);
            }
        }
        Some(out)
    }

    /// Right and left null vectors of the bordered block at `z` (`f64`).
    pub(crate) fn null_data(&self, z: &[f64], p2: f64) -> Option<NullData> {
        let cached = self.null_cache.borrow().as_ref().filter(|c| c.p2 == p2 && c.z.as_slice() == z).map(|c| c.raw.clone());
        let (vr, vi, wr, wi) = match cached {
            Some(raw) => raw,
            None => {
                let (x, p1, omega) = self.unpack(z);
                let (_, jac, _) = self.field_jacobian(&x, p1, p2);
                let a = self.block(&jac);
                let m = self.anti.len();
                let b = self.borders.borrow();
                let omega = if self.kind == CurveKind::Hopf { omega } else { 0.0 };
                // right: [[A − iω, b], [cᴴ, 0]] (v, σ) = (0, 1)
                let (vr, vi, _, _) = bordered_sigma_complex(&a, omega, &b.br, &b.bi, &b.cr, &b.ci, m)?;
                // left: [[A − iω, b], [cᴴ, 0]]ᴴ (w, σ') = (0, 1)
                let (wr, wi) = bordered_left_complex(&a, omega, &b.br, &b.bi, &b.cr, &b.ci, m)?;
                (vr, vi, wr, wi)
            }
        };
        let unit = |re: Vec<f64>, im: Vec<f64>| {
            let s = re.iter().chain(im.iter()).map(|a| a * a).sum::<f64>().sqrt();
            (re.iter().map(|a| a / s).collect::<Vec<_>>(), im.iter().map(|a| a / s).collect::<Vec<_>>())
        };
        let (vr, vi) = unit(vr, vi);
        let (wr, wi) = unit(wr, wi);
        if vr.iter().chain(wr.iter()).chain(vi.iter()).chain(wi.iter()).any(|v| !v.is_finite()) {
            return None;
        }
        Some(NullData { vr, vi, wr, wi })
    }

    /// `G`, `G_z` and `G_{p2}` in closed form (the system's
    /// [`Problem::linearize`]); `None` where the bordered matrix is singular.
    ///
    /// With `M (v, σ) = (0, 1)` and `Mᴴ (w, σ') = (0, 1)` (both solved once
    /// in `f64`), differentiating `M (v, σ) = (0, 1)` along any unknown `ζ`
    /// and multiplying by `(w, σ')ᴴ` gives (the borders are constant)
    ///
    /// ```text
    /// σ_ζ = −wᴴ (A_ζ) v,   A = f_x (fold, BP block) or f_x − iωI (Hopf),   σ_ω = i wᴴ v,
    /// ```
    ///
    /// and `(f_x)_ζ v = ∂²f/∂ζ∂x [v]` is the `ε₁ε₂` part of one `HyperDual64`
    /// pass of `f` with `ε₁` on `ζ` and `ε₂` along `v` (two passes for a
    /// complex `v`), whose `ε₁` part is the column `f_ζ` of the state rows.
    /// So the Jacobian costs `n` `Dual64` passes (`f_x`, for `v` and `w`) and
    /// one (fold, BP) or two (Hopf) `HyperDual64` passes per unknown `ζ` of
    /// `(x, p1, p2)` entering `f`, instead of the nested sweeps of the
    /// default ([`crate::continuation::derivatives::linearize_sweeps`]
    /// through the residual), with which it agrees to round-off. Where the
    /// problem has [`Problem2::jacobian2`], `f_x` and the columns `f_ζ` come
    /// from it in `f64`, and all `(f_x)_ζ v` from one `Dual64` pass of it at
    /// `x + ε v` (two for a complex `v`): `(f_x)_ζ v = d/dε [f_ζ(x + ε v)]`.
    fn closed_form(&self, z: &[f64], p2: f64) -> Option<Linearization<Dyn>>
    where
        DefaultAllocator: DimAllocator<Dyn>,
    {
        let n = self.n();
        let len = self.len();
        let hopf = self.kind == CurveKind::Hopf;
        let (x, p1, omega) = self.unpack::<f64>(z);
        let (f, jac, full) = self.field_jacobian(&x, p1, p2);
        let a = self.block(&jac);
        let m = self.anti.len();
        let b = self.borders.borrow();
        let (vr, vi, sr, si, wr, wi) = if hopf {
            let (vr, vi, sr, si) = bordered_sigma_complex(&a, omega, &b.br, &b.bi, &b.cr, &b.ci, m)?;
            let (wr, wi) = bordered_left_complex(&a, omega, &b.br, &b.bi, &b.cr, &b.ci, m)?;
            *self.null_cache.borrow_mut() = Some(NullCache { z: z.to_vec(), p2, raw: (vr.clone(), vi.clone(), wr.clone(), wi.clone()) });
            (vr, vi, sr, si, wr, wi)
        } else {
            let (v, s) = bordered_sigma(&a, &b.br, &b.cr, m)?;
            let w = bordered_left(&a, &b.br, &b.cr, m)?;
            (v, vec![0.0; m], s, 0.0, w, vec![0.0; m])
        };
        drop(b);
        // v in the full state (zero off the block's coordinates)
        let embed = |u: &[f64]| {
            let mut e = vec![0.0; n];
            for (r, &i) in self.anti.iter().enumerate() {
                e[i] = u[r];
            }
            e
        };
        let (vr_full, vi_full) = (embed(&vr), embed(&vi));
        // −wᴴ u over the block's rows, u = ur + i ui in the full state
        let minus_wh = |ur: &[f64], ui: &[f64]| {
            let (mut re, mut im) = (0.0, 0.0);
            for (r, &i) in self.anti.iter().enumerate() {
                re += wr[r] * ur[i] + wi[r] * ui[i];
                im += wr[r] * ui[i] - wi[r] * ur[i];
            }
            (-re, -im)
        };
        let sym_rows = self.kind == CurveKind::SymmetricBranchPoint;
        let rows: Vec<usize> = if sym_rows { self.sym.clone() } else { (0..n).collect() };
        let p1_col = len - 1;
        let mut gz = DMatrix::<f64>::zeros(len, len);
        let mut gp = DVector::<f64>::zeros(len);
        // the unknowns entering f: the state coordinates of z, p1; then p2
        let dirs: Vec<(Sweep, Option<usize>)> =
            rows.iter().enumerate().map(|(k, &i)| (Sweep::X(i), Some(k))).chain([(Sweep::P1, Some(p1_col)), (Sweep::P2, None)]).collect();
        // with the problem's closed-form J: (f_x)_ζ v for all ζ from one
        // Dual64 pass of J along v (two for a complex v)
        let along = full.and_then(|j| {
            let kr = self.jacobian_along(&x, p1, p2, &vr_full)?;
            let ki = if hopf { self.jacobian_along(&x, p1, p2, &vi_full)? } else { vec![0.0; n * (n + 2)] };
            Some((j, kr, ki))
        });
        for (d, col) in dirs {
            let (fd, bvr, bvi) = match &along {
                Some((j, kr, ki)) => {
                    let c = match d {
                        Sweep::X(i) => i,
                        Sweep::P1 => n,
                        Sweep::P2 => n + 1,
                    };
                    let pick = |m: &[f64]| (0..n).map(|i| m[i * (n + 2) + c]).collect::<Vec<f64>>();
                    (pick(j), pick(kr), pick(ki))
                }
                None => {
                    let (fd, bvr) = hyper_sweep(self.problem, &x, p1, p2, d, &vr_full);
                    let bvi = if hopf { hyper_sweep(self.problem, &x, p1, p2, d, &vi_full).1 } else { vec![0.0; n] };
                    (fd, bvr, bvi)
                }
            };
            let (s_re, s_im) = minus_wh(&bvr, &bvi);
            let mut column: Vec<f64> = rows.iter().map(|&i| fd[i]).collect();
            column.push(s_re);
            if hopf {
                column.push(s_im);
            }
            match col {
                Some(c) => gz.column_mut(c).copy_from_slice(&column),
                None => gp.copy_from_slice(&column),
            }
        }
        if hopf {
            // σ_ω = i wᴴ v
            let (re, im) = {
                let (mr, mi) = minus_wh(&vr_full, &vi_full);
                (-mr, -mi)
            };
            gz[(n, n)] = -im;
            gz[(n + 1, n)] = re;
        }
        let mut g: Vec<f64> = rows.iter().map(|&i| f[i]).collect();
        g.push(sr);
        if hopf {
            g.push(si);
        }
        Some(Linearization::<Dyn> { f: DVector::from_vec(g), fx: gz, fp: gp })
    }

    /// Borders from the singular vectors of the smallest singular value of
    /// the block (`A − iωI` on Hopf curves) at `z`: near-null vectors at a
    /// point near the curve, so the bordered matrix is regular there
    /// whatever the problem. `false` if the SVD fails.
    pub fn init_borders(&self, z: &[f64], p2: f64) -> bool {
        use nalgebra::{Complex, DMatrix};
        let (x, p1, omega) = self.unpack(z);
        let (_, jac, _) = self.field_jacobian(&x, p1, p2);
        let a = self.block(&jac);
        let m = self.anti.len();
        *self.null_cache.borrow_mut() = None;
        let mut b = self.borders.borrow_mut();
        if self.kind == CurveKind::Hopf {
            let mat = DMatrix::<Complex<f64>>::from_fn(m, m, |i, j| Complex::new(a[i * m + j], if i == j { -omega } else { 0.0 }));
            let Some(svd) = mat.try_svd(true, true, 1e-15, 10_000) else { return false };
            let (Some(u), Some(vt)) = (svd.u, svd.v_t) else { return false };
            let k = (0..m).min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j])).unwrap_or(0);
            b.cr = (0..m).map(|i| vt[(k, i)].re).collect();
            b.ci = (0..m).map(|i| -vt[(k, i)].im).collect();
            b.br = (0..m).map(|i| u[(i, k)].re).collect();
            b.bi = (0..m).map(|i| u[(i, k)].im).collect();
        } else {
            let mat = DMatrix::<f64>::from_fn(m, m, |i, j| a[i * m + j]);
            let Some(svd) = mat.try_svd(true, true, 1e-15, 10_000) else { return false };
            let (Some(u), Some(vt)) = (svd.u, svd.v_t) else { return false };
            let k = (0..m).min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j])).unwrap_or(0);
            b.cr = (0..m).map(|i| vt[(k, i)]).collect();
            b.ci = vec![0.0; m];
            b.br = (0..m).map(|i| u[(i, k)]).collect();
            b.bi = vec![0.0; m];
        }
        b.cr.iter().chain(b.ci.iter()).chain(b.br.iter()).chain(b.bi.iter()).all(|v| v.is_finite())
    }

    /// Set the borders to the null vectors at `z`: `c = v`, `b = w` (so the
    /// bordered matrix stays far from singular along the curve). Called by the
    /// curve driver at every accepted point; `false` if they could not be computed.
    pub fn refresh_borders(&self, z: &[f64], p2: f64) -> bool {
        match self.null_data(z, p2) {
            Some(nd) => {
                *self.null_cache.borrow_mut() = None;
                let mut b = self.borders.borrow_mut();
                b.cr = nd.vr;
                b.ci = nd.vi;
                b.br = nd.wr;
                b.bi = nd.wi;
                true
            }
            None => false,
        }
    }
}

/// The perturbed unknown of a [`hyper_sweep`].
#[derive(Clone, Copy)]
enum Sweep {
    X(usize),
    P1,
    P2,
}

/// One `HyperDual64` pass of `f` with `ε₁` on the unknown `d` and `ε₂` along
/// the state direction `v`: `(f_d, (f_x)_d v)` (the `ε₁` and `ε₁ε₂` parts).
fn hyper_sweep<P: Problem2>(problem: &P, x: &OVector<f64, P::N>, p1: f64, p2: f64, d: Sweep, v: &[f64]) -> (Vec<f64>, Vec<f64>)
where
    DefaultAllocator: Allocator<P::N>,
{
    let mut xh: OVector<HyperDual64, P::N> = x.map(HyperDual64::from_re);
    for (xi, &vi) in xh.iter_mut().zip(v) {
        xi.eps2 = vi;
    }
    let (mut q1, mut q2) = (HyperDual64::from_re(p1), HyperDual64::from_re(p2));
    match d {
        Sweep::X(j) => xh[j].eps1 = 1.0,
        Sweep::P1 => q1.eps1 = 1.0,
        Sweep::P2 => q2.eps1 = 1.0,
    }
    let r = problem.residual2(&xh, q1, q2);
    (r.iter().map(|h| h.eps1).collect(), r.iter().map(|h| h.eps1eps2).collect())
}

impl<P: Problem2> Problem for CurveSystem<'_, P>
where
    DefaultAllocator: Allocator<P::N>,
{
    type N = Dyn;

    fn dim(&self) -> Dyn {
        Dyn(self.len())
    }

    fn residual<D: DualScalar>(&self, z: &OVector<D, Dyn>, p: D) -> OVector<D, Dyn>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        let m = self.len();
        match self.augmented(z.as_slice(), p) {
            Some(v) => DVector::from_vec(v),
            None => DVector::from_element(m, D::from(f64::NAN)),
        }
    }

    /// The closed-form Jacobian ([`CurveSystem`]'s `σ_z = −wᴴ (A_z) v`),
    /// non-finite where the bordered matrix is singular.
    fn linearize(&self, z: &OVector<f64, Dyn>, p: f64) -> Linearization<Dyn>
    where
        Self: Sized,
        DefaultAllocator: DimAllocator<Dyn>,
    {
        self.closed_form(z.as_slice(), p).unwrap_or_else(|| {
            let m = self.len();
            Linearization { f: DVector::from_element(m, f64::NAN), fx: DMatrix::from_element(m, m, f64::NAN), fp: DVector::from_element(m, f64::NAN) }
        })
    }

    fn validate(&self, z: &OVector<f64, Dyn>, p: f64) -> std::result::Result<(), String>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        let (x, p1, omega) = self.unpack(z.as_slice());
        if self.kind == CurveKind::Hopf && !omega.is_finite() {
            return Err("Hopf frequency is not finite".into());
        }
        self.problem.validate2(&x, p1, p)
    }

    fn state_weights(&self) -> Option<OVector<f64, Dyn>>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        let w = self.problem.state_weights()?;
        let mut v: Vec<f64> = match self.kind {
            CurveKind::SymmetricBranchPoint => self.sym.iter().map(|&i| w[i]).collect(),
            _ => w.iter().copied().collect(),
        };
        if self.kind == CurveKind::Hopf {
            v.push(1.0);
        }
        v.push(1.0);
        Some(DVector::from_vec(v))
    }

    fn name(&self) -> &str {
        self.problem.name()
    }
}
