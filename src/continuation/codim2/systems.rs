//! The minimally augmented systems whose solution sets are the curves of
//! codimension-one points, as one-parameter [`Problem`]s in `p2`.

use super::super::error::{ContinuationError, Result};
use super::super::problem::{DualScalar, Problem};
use super::dense::{bordered_sigma, bordered_sigma_complex, head, solve_complex, value_and_jacobian};
use super::problem2::Problem2;
use nalgebra::allocator::Allocator;
use nalgebra::{DVector, DefaultAllocator, Dim, Dyn, OVector};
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
/// BifurcationKit.jl's minimally augmented formulation). Its derivatives come
/// from the engine's dual-number sweeps through this residual, which
/// evaluates `f_x` by nested dual numbers (`Dual<D>`) and the bordered solve
/// in the dual scalar. The borders are refreshed at each accepted point to
/// the current null vectors ([`CurveSystem::refresh_borders`]); that changes
/// `σ` but not its zero set.
pub struct CurveSystem<'a, P: Problem2> {
    problem: &'a P,
    kind: CurveKind,
    sym: Vec<usize>,
    anti: Vec<usize>,
    borders: RefCell<Borders>,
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
        Ok(CurveSystem { problem, kind, sym: all.clone(), anti: all, borders: RefCell::new(Borders::generic(m)) })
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
        Ok(CurveSystem { problem, kind: CurveKind::SymmetricBranchPoint, sym, anti, borders: RefCell::new(Borders::generic(m)) })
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

    /// `G(z, p2)` in any dual scalar; `None` where the bordered matrix is singular.
    fn augmented<D: DualScalar>(&self, z: &[D], p2: D) -> Option<Vec<D>> {
        let (x, p1, omega) = self.unpack(z);
        let (f, jac) = value_and_jacobian(self.problem, &x, p1, p2);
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
        let (x, p1, omega) = self.unpack(z);
        let (_, jac) = value_and_jacobian(self.problem, &x, p1, p2);
        let a = self.block(&jac);
        let m = self.anti.len();
        let b = self.borders.borrow();
        let omega = if self.kind == CurveKind::Hopf { omega } else { 0.0 };
        // right: [[A − iω, b], [cᴴ, 0]] (v, σ) = (0, 1)
        let (vr, vi, _, _) = bordered_sigma_complex(&a, omega, &b.br, &b.bi, &b.cr, &b.ci, m)?;
        // left: [[A − iω, b], [cᴴ, 0]]ᴴ (w, σ') = (0, 1), i.e. [[Aᵀ + iω, c], [bᴴ, 0]]
        let mm = m + 1;
        let mut mr = vec![0.0; mm * mm];
        let mut mi = vec![0.0; mm * mm];
        for i in 0..m {
            for j in 0..m {
                mr[i * mm + j] = a[j * m + i];
            }
            mi[i * mm + i] = omega;
            mr[i * mm + m] = b.cr[i];
            mi[i * mm + m] = b.ci[i];
            mr[m * mm + i] = b.br[i];
            mi[m * mm + i] = -b.bi[i];
        }
        let mut rr = vec![0.0; mm];
        rr[m] = 1.0;
        let (yr, yi) = solve_complex(&mr, &mi, &rr, &vec![0.0; mm], mm)?;
        let (wr, wi) = (yr[..m].to_vec(), yi[..m].to_vec());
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

    /// Borders from the singular vectors of the smallest singular value of
    /// the block (`A − iωI` on Hopf curves) at `z`: near-null vectors at a
    /// point near the curve, so the bordered matrix is regular there
    /// whatever the problem. `false` if the SVD fails.
    pub fn init_borders(&self, z: &[f64], p2: f64) -> bool {
        use nalgebra::{Complex, DMatrix};
        let (x, p1, omega) = self.unpack(z);
        let (_, jac) = value_and_jacobian(self.problem, &x, p1, p2);
        let a = self.block(&jac);
        let m = self.anti.len();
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
