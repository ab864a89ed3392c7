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
