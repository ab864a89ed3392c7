//! Output data: points, bifurcations and branches.

use super::problem::{DimAllocator, StateDim};
use super::stability::Stability;
use nalgebra::{Complex, DefaultAllocator, OVector};

/// One corrected point of a branch.
#[derive(Clone, Debug)]
pub struct Point<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// State `x`, corrected to the update and residual tests of
    /// [`crate::continuation::ContinuationSettings`] (`newton_tol`, `residual_tol`).
    pub x: OVector<f64, N>,
    /// Parameter `p`.
    pub p: f64,
    /// State part of the unit tangent `τ = (τ_x, τ_p)`, `‖τ‖_w = 1`.
    pub tangent_x: OVector<f64, N>,
    /// Parameter part `τ_p = dp/ds` of the unit tangent (the fold test function).
    pub tangent_p: f64,
    /// Arclength `s` (in the weighted norm) from the start point.
    pub arclength: f64,
    /// Index of the point: `0` is the start.
    pub step: usize,
    /// Arclength step that produced this point (`0` for the start).
    pub ds: f64,
    /// Newton iterations of the correction (for the chord corrector the
    /// Newton-equivalent count, see the engine documentation).
    pub newton_iterations: usize,
    /// `sign det [[f_x, f_p], [τᵀ]]` (the branch-point test function).
    pub bp_test: f64,
    /// Eigenvalues and stability (if `detect.stability`).
    pub stability: Option<Stability<N>>,
    /// Bifurcations located between the previous point and this one.
    pub bifurcations: Vec<Bifurcation<N>>,
}

/// Kind of a detected codimension-one bifurcation of equilibria.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BifurcationKind {
    /// Limit point: `τ_p = 0`, a real eigenvalue crosses zero.
    Fold,
    /// Simple branch point (transcritical/pitchfork): `det [[f_x, f_p], [τᵀ]] = 0`.
    BranchPoint,
    /// Andronov–Hopf: a complex pair `±iω` on the imaginary axis.
    Hopf,
}

/// Criticality of a Hopf bifurcation from the sign of `l1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Criticality {
    /// `l1 < 0`: stable limit cycles are born.
    Supercritical,
    /// `l1 > 0`: unstable limit cycles.
    Subcritical,
    /// `l1 = 0` to working precision (`|l1| ≤ 1e-12`).
    Degenerate,
}

/// Hopf-specific data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HopfInfo {
    /// Frequency `ω = |Im λ|` of the critical pair.
    pub omega: f64,
    /// First Lyapunov coefficient (Kuznetsov's normalisation, see
    /// [`crate::continuation::first_lyapunov_coefficient`]); `None` if it
    /// could not be computed (e.g. `f_x` singular at the Hopf point).
    pub l1: Option<f64>,
    /// Sign of `l1`, if available.
    pub criticality: Option<Criticality>,
}

/// Estimated error of a located point: `x` in the max-norm, `p` absolute.
///
/// For a point refined by Newton these are the sizes of the last update (an
/// upper estimate once Newton converges quadratically); for a point located by
/// bracketing, the bracket width times the tangent's components plus the
/// last update of the point's correction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Accuracy {
    /// Error estimate `‖Δx‖_∞` of the state.
    pub x: f64,
    /// Error estimate `|Δp|` of the parameter.
    pub p: f64,
}

/// A located bifurcation point.
#[derive(Clone, Debug)]
pub struct Bifurcation<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// What was detected.
    pub kind: BifurcationKind,
    /// Parameter value.
    pub p: f64,
    /// State.
    pub x: OVector<f64, N>,
    /// State part of the unit branch tangent at the point.
    pub tangent_x: OVector<f64, N>,
    /// Parameter part of the unit branch tangent.
    pub tangent_p: f64,
    /// Arclength along the branch.
    pub arclength: f64,
    /// Index of the branch point *after* which it lies.
    pub step: usize,
    /// Eigenvalues of `f_x` at the bifurcation (if stability is computed).
    pub eigenvalues: Option<OVector<Complex<f64>, N>>,
    /// Number of unstable eigenvalues before the bifurcation.
    pub unstable_before: Option<usize>,
    /// Number of unstable eigenvalues after the bifurcation.
    pub unstable_after: Option<usize>,
    /// Value of the test function at the located point (≈ 0).
    pub test_value: f64,
    /// `true` if the point's defining system converged: for a fold, Newton
    /// on the minimally augmented system `f = 0, g = 0` (`g` the bordered
    /// singularity test of `f_x`, see the engine documentation) met the
    /// update and residual tests; for the other kinds, the zero of the test
    /// function was bracketed to `location_tol` in arclength with every
    /// correction converged. `false` if not (a degenerate point, a
    /// correction that only stalled next to a nearly singular matrix, a sign
    /// change not confirmed between the two points): then the point is the
    /// best estimate and [`Bifurcation::accuracy`] says how good it is.
    pub located: bool,
    /// Width (in arclength) of the final bracket around the zero of the test
    /// function.
    pub location_error: f64,
    /// Achieved accuracy (estimated error) of the point in `x` and `p`.
    pub accuracy: Accuracy,
    /// Frequency and first Lyapunov coefficient for a Hopf point.
    pub hopf: Option<HopfInfo>,
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum StopReason {
    /// `max_steps` points were computed.
    MaxSteps,
    /// The last point left `[p_min, p_max]` (it is kept in the branch).
    ParameterBound,
    /// An error stopped the run (the points before it are kept).
    Error(super::error::ContinuationError),
}

/// A computed branch.
#[derive(Clone, Debug)]
pub struct Branch<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// All points, start first.
    pub points: Vec<Point<N>>,
    /// All located bifurcations, in order along the branch.
    pub bifurcations: Vec<Bifurcation<N>>,
    /// Why the run ended.
    pub stop_reason: StopReason,
}
