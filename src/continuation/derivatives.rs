//! Exact derivatives of the vector field from forward-mode (hyper-)dual numbers.
//!
//! * [`linearize`]: `f`, `f_x`, `f_p` by [`Problem::linearize`]: by default
//!   `n + 1` `Dual64` sweeps ([`linearize_sweeps`], allocation-free for fixed
//!   sizes; one `DualSVec64<n + 1>` pass, [`StateDim::linearize_vector_dual`],
//!   measured slower), or a problem's own exact linearisation.
//! * [`second_derivative`]: `B(u, v) = ∂²/∂s∂t f(z + s u + t v)|₀` in the extended
//!   space `z = (x, p)`, from one `HyperDual64` evaluation.
//! * [`third_derivative`]: `C(u, v, w) = ∂³/∂s∂t∂r f(x + s u + t v + r w, p)|₀`
//!   from one `HyperHyperDual64` evaluation.
//! * [`complex_second_derivative`], [`complex_third_derivative`]: the same for
//!   complex arguments, by multilinearity over real and imaginary parts.

use super::problem::{DimAllocator, Problem, StateDim};
use nalgebra::{Complex, DefaultAllocator, OMatrix, OVector};
use num_dual::{Dual64, HyperDual64, HyperHyperDual64};

/// Value and first derivatives of `f` at `(x, p)`.
#[derive(Clone, Debug)]
pub struct Linearization<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// `f(x, p)`.
    pub f: OVector<f64, N>,
    /// `f_x(x, p)` (the stability Jacobian).
    pub fx: OMatrix<f64, N, N>,
    /// `f_p(x, p)`.
    pub fp: OVector<f64, N>,
}

impl<N: StateDim> Linearization<N>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// `true` if every entry of `f`, `f_x`, `f_p` is finite.
    pub fn is_finite(&self) -> bool {
        self.f.as_slice().iter().chain(self.fx.as_slice()).chain(self.fp.as_slice()).all(|v| v.is_finite())
    }
}

/// `f(x, p)` in plain `f64`.
pub fn residual<P: Problem>(problem: &P, x: &OVector<f64, P::N>, p: f64) -> OVector<f64, P::N>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    problem.residual(x, p)
}

/// `f`, `f_x` and `f_p` at `(x, p)`, exact, by [`Problem::linearize`]
/// (default: [`StateDim::linearize`], `n + 1` `Dual64` sweeps).
#[inline]
pub fn linearize<P: Problem>(problem: &P, x: &OVector<f64, P::N>, p: f64) -> Linearization<P::N>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    problem.linearize(x, p)
}

/// `f`, `f_x` and `f_p` at `(x, p)` by `n + 1` forward-mode `Dual64` sweeps:
/// column `j` of `f_x` is `ε`-part of `f(x + ε e_j, p)`, and `f_p` is the
/// `ε`-part of `f(x, p + ε)`.
pub fn linearize_sweeps<P: Problem>(problem: &P, x: &OVector<f64, P::N>, p: f64) -> Linearization<P::N>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let n = problem.dim();
    let nn = x.nrows();
    let mut fx = OMatrix::<f64, P::N, P::N>::zeros_generic(n, n);
    let mut xd: OVector<Dual64, P::N> = x.map(Dual64::from_re);
    let pd = Dual64::from_re(p);
    let mut f = OVector::<f64, P::N>::zeros_generic(n, nalgebra::U1);
    for j in 0..nn {
        xd[j].eps = 1.0;
        let r = problem.residual(&xd, pd);
        xd[j].eps = 0.0;
        if j == 0 {
            for i in 0..nn {
                f[i] = r[i].re;
            }
        }
        for i in 0..nn {
            fx[(i, j)] = r[i].eps;
        }
    }
    let r = problem.residual(&xd, Dual64::new(p, 1.0));
    let fp = r.map(|d| d.eps);
    if nn == 0 {
        f = r.map(|d| d.re);
    }
    Linearization { f, fx, fp }
}

/// Second directional derivative in the extended space `z = (x, p)`:
/// `B((u, u_p), (v, v_p)) = ∂²/∂s∂t f(x + s u + t v, p + s u_p + t v_p)` at `s = t = 0`,
/// evaluated exactly with one `HyperDual64` pass.
pub fn second_derivative<P: Problem>(
    problem: &P,
    x: &OVector<f64, P::N>,
    p: f64,
    u: (&OVector<f64, P::N>, f64),
    v: (&OVector<f64, P::N>, f64),
) -> OVector<f64, P::N>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let xd = x.zip_zip_map(u.0, v.0, |xi, ui, vi| HyperDual64::new(xi, ui, vi, 0.0));
    let pd = HyperDual64::new(p, u.1, v.1, 0.0);
    problem.residual(&xd, pd).map(|d| d.eps1eps2)
}

/// Third directional derivative in the state at fixed `p`:
/// `C(u, v, w) = ∂³/∂s∂t∂r f(x + s u + t v + r w, p)` at `0`, one `HyperHyperDual64` pass.
pub fn third_derivative<P: Problem>(
    problem: &P,
    x: &OVector<f64, P::N>,
    p: f64,
    u: &OVector<f64, P::N>,
    v: &OVector<f64, P::N>,
    w: &OVector<f64, P::N>,
) -> OVector<f64, P::N>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let mut xd = x.zip_zip_map(u, v, |xi, ui, vi| {
        HyperHyperDual64::new(xi, ui, vi, 0.0, 0.0, 0.0, 0.0, 0.0)
    });
    for (d, wi) in xd.iter_mut().zip(w.iter()) {
        d.eps3 = *wi;
    }
    let pd = HyperHyperDual64::from_re(p);
    problem.residual(&xd, pd).map(|d| d.eps1eps2eps3)
}

fn split<N: StateDim>(z: &OVector<Complex<f64>, N>) -> (OVector<f64, N>, OVector<f64, N>)
where
    DefaultAllocator: DimAllocator<N>,
{
    (z.map(|c| c.re), z.map(|c| c.im))
}

fn join<N: StateDim>(re: OVector<f64, N>, im: &OVector<f64, N>) -> OVector<Complex<f64>, N>
where
    DefaultAllocator: DimAllocator<N>,
{
    re.zip_map(im, Complex::new)
}

/// `B(u, v)` in the state (fixed `p`) for complex `u = u_r + i u_i`, `v = v_r + i v_i`:
/// `B(u, v) = B(u_r, v_r) − B(u_i, v_i) + i [B(u_r, v_i) + B(u_i, v_r)]`.
pub fn complex_second_derivative<P: Problem>(
    problem: &P,
    x: &OVector<f64, P::N>,
    p: f64,
    u: &OVector<Complex<f64>, P::N>,
    v: &OVector<Complex<f64>, P::N>,
) -> OVector<Complex<f64>, P::N>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let (ur, ui) = split(u);
    let (vr, vi) = split(v);
    let b = |a: &OVector<f64, P::N>, c: &OVector<f64, P::N>| {
        second_derivative(problem, x, p, (a, 0.0), (c, 0.0))
    };
    let re = b(&ur, &vr) - b(&ui, &vi);
    let im = b(&ur, &vi) + b(&ui, &vr);
    join(re, &im)
}

/// `C(u, v, w)` in the state (fixed `p`) for complex arguments, expanded by
/// trilinearity into eight real third derivatives.
pub fn complex_third_derivative<P: Problem>(
    problem: &P,
    x: &OVector<f64, P::N>,
    p: f64,
    u: &OVector<Complex<f64>, P::N>,
    v: &OVector<Complex<f64>, P::N>,
    w: &OVector<Complex<f64>, P::N>,
) -> OVector<Complex<f64>, P::N>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let (ur, ui) = split(u);
    let (vr, vi) = split(v);
    let (wr, wi) = split(w);
    let c = |a: &OVector<f64, P::N>, b: &OVector<f64, P::N>, d: &OVector<f64, P::N>| {
        third_derivative(problem, x, p, a, b, d)
    };
    let re = c(&ur, &vr, &wr) - c(&ur, &vi, &wi) - c(&ui, &vr, &wi) - c(&ui, &vi, &wr);
    let im = c(&ur, &vr, &wi) + c(&ur, &vi, &wr) + c(&ui, &vr, &wr) - c(&ui, &vi, &wi);
    join(re, &im)
}
