//! Textbook problems shared by the continuation tests.

use nalgebra::{allocator::Allocator, Const, DefaultAllocator, Dyn, OVector};
use nanoswim::continuation::{DualScalar, Problem};

/// Cusp normal form `x' = p + x - x^3`: folds at `p = -+2/(3 sqrt 3)`, `x = +-1/sqrt 3`.
pub struct Cusp;
impl Problem for Cusp {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new(p + x[0] - x[0] * x[0] * x[0])
    }
}

/// Pitchfork normal form `x' = p x - x^3`: branch point at `p = 0`.
pub struct Pitchfork;
impl Problem for Pitchfork {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new(p * x[0] - x[0] * x[0] * x[0])
    }
}

/// Bratu u'' + λ e^u = 0 on (0,1), u(0)=u(1)=0, N interior points, as u' = D2 u + λ e^u.
pub struct Bratu {
    pub n: usize,
}
impl Problem for Bratu {
    type N = Dyn;
    fn dim(&self) -> Dyn {
        Dyn(self.n)
    }
    fn residual<D: DualScalar>(&self, u: &OVector<D, Dyn>, lambda: D) -> OVector<D, Dyn>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        let n = self.n;
        let h2 = ((n + 1) as f64).powi(2);
        OVector::<D, Dyn>::from_fn(n, |i, _| {
            let left = if i == 0 { D::from(0.0) } else { u[i - 1] };
            let right = if i + 1 == n { D::from(0.0) } else { u[i + 1] };
            (left + right - u[i] * 2.0) * h2 + lambda * u[i].exp()
        })
    }
    fn name(&self) -> &str {
        "bratu"
    }
}

/// Transcritical normal form `x' = p x - x^2`: branches `x = 0` and `x = p`, branch point at `p = 0`.
pub struct Transcritical;
impl Problem for Transcritical {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new(p * x[0] - x[0] * x[0])
    }
}

/// Hopf normal form `x' = mu x - w y + s x (x²+y²)`, `y' = w x + mu y + s y (x²+y²)`:
/// Hopf at `mu = 0` with frequency `w` and `l1 = 2 s / w` (Kuznetsov's normalisation).
pub struct HopfNormal {
    pub omega: f64,
    pub sigma: f64,
}
impl Problem for HopfNormal {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, mu: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let r2 = x[0] * x[0] + x[1] * x[1];
        OVector::<D, Const<2>>::new(
            mu * x[0] - x[1] * self.omega + x[0] * r2 * self.sigma,
            x[0] * self.omega + mu * x[1] + x[1] * r2 * self.sigma,
        )
    }
}

/// The pair-collision reproducer `x' = p x + y - x r²`, `y' = -(0.01 - p) x + p y - y r²`
/// (`r² = x² + y²`) on its trivial branch `x = y = 0`: eigenvalues `p ± sqrt(p - 0.01)`,
/// so a Hopf at `p = 0` (frequency 0.1), the pair turns real at `p = 0.01` and one real
/// eigenvalue returns through zero at the branch point `det f_x = p² - p + 0.01 = 0`,
/// `p = (1 - sqrt(0.96)) / 2` (and again at `(1 + sqrt(0.96)) / 2`).
pub struct PairCollision;
impl Problem for PairCollision {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, p: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let r2 = x[0] * x[0] + x[1] * x[1];
        OVector::<D, Const<2>>::new(
            p * x[0] + x[1] - x[0] * r2,
            -(-p + 0.01) * x[0] + p * x[1] - x[1] * r2,
        )
    }
}

/// Brusselator `u' = A - (B + 1) u + u² v`, `v' = B u - u² v`, continued in `B`:
/// equilibrium `(A, B/A)`, Hopf at `B = 1 + A²` with frequency `A`.
pub struct Brusselator {
    pub a: f64,
}
impl Problem for Brusselator {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, b: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let (u, v) = (x[0], x[1]);
        let u2v = u * u * v;
        OVector::<D, Const<2>>::new(-(b + 1.0) * u + u2v + self.a, b * u - u2v)
    }
}

/// Uppal-Ray-Poore CSTR (first-order exothermic reaction, `γ → ∞`), continued in the
/// Damköhler number `Da`: `x1' = -x1 + Da (1 - x1) e^{x2}`,
/// `x2' = -x2 + B Da (1 - x1) e^{x2} - β x2`.
/// Steady states in closed form along `y = x2`: `x1 = (1 + β) y / B`,
/// `Da = x1 e^{-y} / (1 - x1)`; there `E = Da e^{y} = x1 / (1 - x1)` and
/// `tr f_x = (1 + β) y - (2 + β) - E`, `det f_x = (1 + β) (1 + E - y)`.
pub struct Cstr {
    pub b: f64,
    pub beta: f64,
}
impl Cstr {
    /// `(x1, Da, tr f_x, det f_x)` on the steady-state curve at `x2 = y`.
    pub fn along(&self, y: f64) -> (f64, f64, f64, f64) {
        let x1 = (1.0 + self.beta) * y / self.b;
        let e = x1 / (1.0 - x1);
        let da = x1 * (-y).exp() / (1.0 - x1);
        (x1, da, (1.0 + self.beta) * y - (2.0 + self.beta) - e, (1.0 + self.beta) * (1.0 + e - y))
    }
}
impl Problem for Cstr {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, da: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let r = da * (-x[0] + 1.0) * x[1].exp();
        OVector::<D, Const<2>>::new(-x[0] + r, -x[1] + r * self.b - x[1] * self.beta)
    }
}

/// A planar system with quadratic terms only, in the Hopf normal coordinates:
/// `x' = mu x - w y + f(x, y)`, `y' = w x + mu y + g(x, y)`,
/// `f = a1 x² + a2 x y + a3 y²`, `g = b1 x² + b2 x y + b3 y²`.
pub struct QuadraticHopf {
    pub omega: f64,
    pub a: [f64; 3],
    pub b: [f64; 3],
}
impl Problem for QuadraticHopf {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, mu: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let (u, v) = (x[0], x[1]);
        let (a, b) = (self.a, self.b);
        let f = u * u * a[0] + u * v * a[1] + v * v * a[2];
        let g = u * u * b[0] + u * v * b[1] + v * v * b[2];
        OVector::<D, Const<2>>::new(mu * u - v * self.omega + f, u * self.omega + mu * v + g)
    }
}

/// A transcritical point followed by a Hopf point on the crossing branch:
/// `x' = p x - x²`, `y' = (x - c) y - z`, `z' = y + (x - c) z`. Trivial branch
/// `x = y = z = 0` (stable for `p < 0`, no Hopf); branch point at `p = 0`;
/// crossing branch `x = p`, `y = z = 0` with a Hopf at `p = c` (frequency 1).
pub struct TranscriticalThenHopf {
    pub c: f64,
}
impl Problem for TranscriticalThenHopf {
    type N = Const<3>;
    fn dim(&self) -> Const<3> {
        Const::<3>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<3>>, p: D) -> OVector<D, Const<3>>
    where
        DefaultAllocator: Allocator<Const<3>>,
    {
        let mu = x[0] - self.c;
        OVector::<D, Const<3>>::new(p * x[0] - x[0] * x[0], mu * x[1] - x[2], x[1] + mu * x[2])
    }
}

/// A transcritical point on a curved trivial branch, in distorted coordinates:
/// `a = x0 - 0.3 x1²`, `b = x1`, `a' = p a - a² + 0.5 a b`, `b' = p + p² - b`,
/// equations mixed. Trivial branch `a = 0`, `b = p + p²`; crossing branch
/// `a = p + 0.5 b`; branch point at `p = 0` (and where `p + 0.5 (p + p²) = 0`, `p = -3`).
pub struct CurvedTranscritical;
impl Problem for CurvedTranscritical {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, p: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let b = x[1];
        let a = x[0] - b * b * 0.3;
        let ga = p * a - a * a + a * b * 0.5;
        let gb = p + p * p - b;
        OVector::<D, Const<2>>::new(ga + gb * 0.2, gb - ga * 0.1)
    }
}
