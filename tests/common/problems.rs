//! Textbook problems shared by the continuation tests.

use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector};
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
