//! The scalar type the physics is written in.

use num_dual::DualNum;

/// Any forward-mode (hyper-)dual number over `f64`, or `f64` itself.
///
/// Every function of the model is generic over this trait, so that the
/// Jacobians (and higher derivatives) used by the continuation and stability
/// code come from [`num_dual`] rather than from finite differences. Examples:
/// `f64`, [`num_dual::Dual64`], [`num_dual::DualSVec64<5>`],
/// [`num_dual::HyperDual64`], [`num_dual::HyperHyperDual64`].
pub trait DualScalar: DualNum<Primitive = f64> + Copy {}

impl<T: DualNum<Primitive = f64> + Copy> DualScalar for T {}

/// A constant as a dual number.
#[inline]
pub(crate) fn c<D: DualScalar>(v: f64) -> D {
    D::from(v)
}

/// `(x, omega)` as `Dual64` numbers seeded in direction `j` (`x_j` for
/// `j < 4`, `omega` for `j = 4`): one forward sweep gives the `j`-th column
/// of the Jacobian of a field `f(x, omega)` (the tests' reference for the
/// closed-form linearisations).
#[cfg(test)]
pub(crate) fn seeded(x: &nalgebra::Vector4<f64>, omega: f64, j: usize) -> (nalgebra::Vector4<num_dual::Dual64>, num_dual::Dual64) {
    let mut xd = x.map(num_dual::Dual64::from);
    let mut od = num_dual::Dual64::from(omega);
    if j < 4 {
        xd[j].eps = 1.0;
    } else {
        od.eps = 1.0;
    }
    (xd, od)
}
