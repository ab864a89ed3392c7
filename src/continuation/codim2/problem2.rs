//! Two-parameter vector fields `x' = f(x, p1, p2)` and the one-parameter
//! problems obtained by freezing one parameter.

use super::super::derivatives::Linearization;
use super::super::problem::{DimAllocator, DualScalar, Problem, StateDim};
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector};

/// An autonomous vector field `x' = f(x, p1, p2)` with two scalar parameters,
/// written once generically over a dual-number scalar (as [`Problem`]), so
/// that every derivative the two-parameter systems need — `f_x`, `f_{p1}`,
/// `f_{p2}`, and the second derivatives of the bordered test functions —
/// comes out exactly from (nested or hyper-) dual numbers.
///
/// `p1` is the parameter of the one-parameter runs (the "primary" one, e.g.
/// the field frequency), `p2` the one the codimension-one points are
/// continued in. [`Freeze`] gives the one-parameter [`Problem`] in either.
pub trait Problem2 {
    /// State dimension: `Const<k>` or `Dyn`.
    type N: StateDim;

    /// The state dimension `n`.
    fn dim(&self) -> Self::N;

    /// The vector field `f(x, p1, p2)`, generic over the (dual) scalar type.
    fn residual2<D: DualScalar>(&self, x: &OVector<D, Self::N>, p1: D, p2: D) -> OVector<D, Self::N>
    where
        DefaultAllocator: Allocator<Self::N>;

    /// `f(x, p1, p2)` and its Jacobian `J = [f_x | f_{p1} | f_{p2}]`
    /// (row-major, `n × (n + 2)`) in closed form, generic over the (dual)
    /// scalar, if the problem has them (default `None`: the augmented systems
    /// then form `f_x` by `n` nested-dual passes of
    /// [`Problem2::residual2`] and `(f_x)_ζ v` by hyper-dual passes). It
    /// must agree with the derivatives of `residual2` (NaN where that is
    /// undefined).
    ///
    /// Given, it is also the "second derivative along `v`" of the curve
    /// systems: by the symmetry of second derivatives
    /// `(f_x)_{ζ} v = ∂/∂ζ (f_x v) = d/dε [f_ζ(x + ε v)]`, so one `Dual64`
    /// pass of `jacobian2` at `x + ε v` gives in its `ε` parts the columns
    /// `(f_x)_ζ v` for all `ζ ∈ (x, p1, p2)` at once (two passes for a
    /// complex `v`).
    #[allow(clippy::type_complexity)]
    fn jacobian2<D: DualScalar>(&self, _x: &OVector<D, Self::N>, _p1: D, _p2: D) -> Option<(OVector<D, Self::N>, Vec<D>)>
    where
        DefaultAllocator: Allocator<Self::N>,
    {
        None
    }

    /// Domain check of a corrected point (default: accept all); `Err(message)`
    /// stops a run with [`crate::continuation::ContinuationError::Domain`].
    fn validate2(&self, _x: &OVector<f64, Self::N>, _p1: f64, _p2: f64) -> std::result::Result<(), String>
    where
        DefaultAllocator: Allocator<Self::N>,
    {
        Ok(())
    }

    /// Positive weights of the state components in the continuation norm (default: ones).
    fn state_weights(&self) -> Option<OVector<f64, Self::N>>
    where
        DefaultAllocator: Allocator<Self::N>,
    {
        None
    }

    /// A short name for messages.
    fn name(&self) -> &str {
        "two-parameter problem"
    }
}

/// Which parameter of a [`Problem2`] is free.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Free {
    /// `p1` free, `p2` fixed.
    First,
    /// `p2` free, `p1` fixed.
    Second,
}

/// The one-parameter problem `x' = f(x, p, fixed)` ([`Free::First`]) or
/// `x' = f(x, fixed, p)` ([`Free::Second`]) of a [`Problem2`]: any
/// two-parameter problem runs in the one-parameter engine this way.
#[derive(Clone, Copy, Debug)]
pub struct Freeze<'a, P: Problem2> {
    /// The two-parameter problem.
    pub problem: &'a P,
    /// Which parameter is the continuation parameter.
    pub free: Free,
    /// The value of the other one.
    pub fixed: f64,
}

impl<'a, P: Problem2> Freeze<'a, P> {
    /// `p1` free at `p2 = fixed`.
    pub fn first(problem: &'a P, p2: f64) -> Self {
        Freeze { problem, free: Free::First, fixed: p2 }
    }
    /// `p2` free at `p1 = fixed`.
    pub fn second(problem: &'a P, p1: f64) -> Self {
        Freeze { problem, free: Free::Second, fixed: p1 }
    }
    fn split(&self, p: f64) -> (f64, f64) {
        match self.free {
            Free::First => (p, self.fixed),
            Free::Second => (self.fixed, p),
        }
    }
}

impl<P: Problem2> Problem for Freeze<'_, P> {
    type N = P::N;
    fn dim(&self) -> P::N {
        self.problem.dim()
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, P::N>, p: D) -> OVector<D, P::N>
    where
        DefaultAllocator: Allocator<P::N>,
    {
        let c = D::from(self.fixed);
        match self.free {
            Free::First => self.problem.residual2(x, p, c),
            Free::Second => self.problem.residual2(x, c, p),
        }
    }
    /// [`Problem2::jacobian2`] where the problem has it (the columns of
    /// `f_x` and of the free parameter), the dual-number sweeps otherwise.
    fn linearize(&self, x: &OVector<f64, P::N>, p: f64) -> Linearization<P::N>
    where
        Self: Sized,
        DefaultAllocator: DimAllocator<P::N>,
    {
        let (p1, p2) = self.split(p);
        let Some((f, jac)) = self.problem.jacobian2(x, p1, p2) else {
            return <P::N as StateDim>::linearize(self, x, p);
        };
        let (nd, _) = x.shape_generic();
        let n = nd.value();
        let col = match self.free {
            Free::First => n,
            Free::Second => n + 1,
        };
        let fx = OMatrix::<f64, P::N, P::N>::from_fn_generic(nd, nd, |i, j| jac[i * (n + 2) + j]);
        let fp = OVector::<f64, P::N>::from_fn_generic(nd, nalgebra::U1, |i, _| jac[i * (n + 2) + col]);
        Linearization { f, fx, fp }
    }
    fn validate(&self, x: &OVector<f64, P::N>, p: f64) -> std::result::Result<(), String>
    where
        DefaultAllocator: Allocator<P::N>,
    {
        let (p1, p2) = self.split(p);
        self.problem.validate2(x, p1, p2)
    }
    fn state_weights(&self) -> Option<OVector<f64, P::N>>
    where
        DefaultAllocator: Allocator<P::N>,
    {
        self.problem.state_weights()
    }
    fn name(&self) -> &str {
        self.problem.name()
    }
}
