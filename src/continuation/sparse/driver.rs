//! The sparse pseudo-arclength driver: the dense engine's predictor–corrector
//! and step control on sparse data structures.

use super::eigen::{rightmost, EigenRequest, Spectrum, Warm};
use super::gmres::{FreeLinearization, GmresSettings, MatrixFreeSolver, Preconditioner};
use super::hopf::{sparse_first_lyapunov, sparse_locate_hopf};
use super::lu::{ComplexShiftedLu, ShiftedLu};
use super::pattern::{SparseLinearization, SparsityPattern};
use super::solver::SparseSolver;
use super::{SparseProblem, SparseSettings};
use crate::continuation::branch_point::refine_branch_point_with;
use crate::continuation::detection::illinois;
use crate::continuation::error::{ContinuationError, Result};
use crate::continuation::fold::refine_fold_with;
use crate::continuation::hopf::{criticality_of, HopfSettings};
use crate::continuation::linalg::Weights;
use crate::continuation::newton::{correct_arclength_from_with, correct_arclength_with, correct_fixed_p_with, max_abs, residual_ok_with, unit_tangent_with, Corrected};
use crate::continuation::point::{Accuracy, Bifurcation, BifurcationKind, Branch, HopfInfo, Point, StopReason};
use crate::continuation::settings::ContinuationSettings;
use crate::continuation::problem::Problem;
use crate::continuation::stability::Stability;
use crate::continuation::solver::BorderedSolver;
use crate::continuation::StartPoint;
use nalgebra::{Complex, DVector, Dyn};
use std::cell::RefCell;

/// A corrected point with its linearisation.
type Corr = Corrected<Dyn, Lin>;

/// The linear algebra of a run: sparse LU, or matrix-free GMRES.
enum Backend<'a, P: Problem<N = Dyn>> {
    Lu(SparseSolver),
    Free(MatrixFreeSolver<'a, P>),
}

/// The linearisation of either [`Backend`].
#[derive(Clone)]
enum Lin {
    Lu(SparseLinearization),
    Free(FreeLinearization),
}

impl Lin {
    fn f(&self) -> &DVector<f64> {
        match self {
            Lin::Lu(l) => &l.f,
            Lin::Free(l) => &l.f,
        }
    }
}

const MISMATCH: ContinuationError = ContinuationError::SingularJacobian { context: "linearisation of another backend" };

impl<P: Problem<N = Dyn>> Backend<'_, P> {
    /// Number of factorisations so far.
    fn count(&self) -> u64 {
        match self {
            Backend::Lu(s) => s.bordered().count,
            Backend::Free(s) => s.count,
        }
    }
}

impl<P: Problem<N = Dyn>> BorderedSolver<Dyn> for Backend<'_, P> {
    type Lin = Lin;

    fn linearize<Q: Problem<N = Dyn>>(&self, problem: &Q, x: &DVector<f64>, p: f64) -> Lin {
        match self {
            Backend::Lu(s) => Lin::Lu(s.linearize(problem, x, p)),
            Backend::Free(s) => Lin::Free(s.linearize(problem, x, p)),
        }
    }

    fn f(lin: &Lin) -> &DVector<f64> {
        lin.f()
    }

    fn fp(lin: &Lin) -> &DVector<f64> {
        match lin {
            Lin::Lu(l) => &l.fp,
            Lin::Free(l) => &l.fp,
        }
    }

    fn is_finite(lin: &Lin) -> bool {
        match lin {
            Lin::Lu(l) => l.is_finite(),
            Lin::Free(l) => MatrixFreeSolver::<P>::is_finite(l),
        }
    }

    fn fx_norm_inf(&self, lin: &Lin) -> f64 {
        match (self, lin) {
            (Backend::Lu(s), Lin::Lu(l)) => s.fx_norm_inf(l),
            (Backend::Free(s), Lin::Free(l)) => s.fx_norm_inf(l),
            _ => f64::NAN,
        }
    }

    fn factor(&mut self, lin: &Lin, b: &DVector<f64>, c: &DVector<f64>, d: f64, null: (&DVector<f64>, f64), context: &'static str) -> Result<()> {
        match (self, lin) {
            (Backend::Lu(s), Lin::Lu(l)) => s.factor(l, b, c, d, null, context),
            (Backend::Free(s), Lin::Free(l)) => s.factor(l, b, c, d, null, context),
            _ => Err(MISMATCH),
        }
    }

    fn reborder(&mut self, c: &DVector<f64>, d: f64) -> Result<bool> {
        match self {
            Backend::Lu(s) => s.reborder(c, d),
            Backend::Free(s) => s.reborder(c, d),
        }
    }

    fn solve(&self, rx: &DVector<f64>, rp: f64) -> Result<(DVector<f64>, f64)> {
        match self {
            Backend::Lu(s) => s.solve(rx, rp),
            Backend::Free(s) => s.solve(rx, rp),
        }
    }

    fn solve_transpose(&self, rx: &DVector<f64>, rp: f64) -> Result<(DVector<f64>, f64)> {
        match self {
            Backend::Lu(s) => s.solve_transpose(rx, rp),
            Backend::Free(s) => s.solve_transpose(rx, rp),
        }
    }

    fn contracted_hessian<Q: Problem<N = Dyn>>(&self, problem: &Q, x: &DVector<f64>, p: f64, w: &DVector<f64>, v: (&DVector<f64>, f64)) -> (DVector<f64>, f64) {
        match self {
            Backend::Lu(s) => s.contracted_hessian(problem, x, p, w, v),
            Backend::Free(s) => s.contracted_hessian(problem, x, p, w, v),
        }
    }
}

/// Everything evaluated at a corrected point.
#[derive(Clone)]
struct Sample {
    c: Corr,
    tx: DVector<f64>,
    tp: f64,
    spec: Option<Spectrum>,
}

/// The linear algebra of a run (factorisations reused along it).
struct Work<'a, P: Problem<N = Dyn>> {
    solver: Backend<'a, P>,
    /// `f_x − σ I` for the eigensolver (sparse LU backend only).
    shifted: Option<ShiftedLu>,
    /// Start vector of the next eigen solve: the last eigenvectors' sum.
    warm: Warm,
    /// The real `2n` form of `f_x − sI` for complex shifts (made at the
    /// first Hopf point).
    complex: Option<ComplexShiftedLu>,
}

/// Pseudo-arclength continuation of a large sparse problem, one [`Point`]
/// per [`Iterator::next`] call: the same algorithm, settings, step control
/// and output as [`crate::continuation::Continuation`], on sparse data.
///
/// * `f_x` lives on the problem's [`SparsityPattern`] (declared, or
///   detected once at the start) and is assembled from one `Dual64` sweep
///   per colour of a column colouring, plus one for `f_p`.
/// * Every linear solve uses faer's sparse LU of the bordered matrix
///   `[[f_x, f_p], [c_xᵀ, c_p]]` (size `n + 1`, the pattern of `f_x` with a full
///   last row and column); its symbolic factorisation is computed once and
///   reused for every point. The corrector is the dense engine's own
///   (chord iteration, then Newton, with its scale-invariant update and
///   residual tests) run on this sparse solver, so `s·f` gives the same
///   points as `f` for any `s > 0`.
/// * Stability: the [`SparseSettings::nev`] eigenvalues of `f_x` nearest the
///   shift `σ`, by shift-invert Arnoldi on the sparse LU of `f_x − σ I`
///   ([`Spectrum`]); `Point::stability` holds these tracked eigenvalues (not
///   all `n`). Whenever the unstable count changes between two points, both
///   are recomputed with twice as many eigenvalues and another start
///   vector, and the larger computation is kept.
/// * Test functions: fold = sign change of `τ_p`, then Newton on the
///   minimally augmented fold system (the engine's fold solver on the sparse
///   solver, second derivatives from one hyper-dual sweep per colour):
///   `located` means that system converged; Hopf = the count of
///   unstable non-real tracked eigenvalues changes by ±2 together with the
///   unstable count, bracketed on the real part of the critical pair, then
///   Newton on the Hopf defining system (`f = 0`, `f_x q = iω q`, `q_k = 1`;
///   sparse Jacobian and LU): `located` means it converged inside the step;
///   branch point = a real tracked eigenvalue crosses zero without a fold
///   (bracketed on that eigenvalue, so branch points need
///   `detect.stability`), then Newton on the minimally augmented branch
///   point system (`f + β b = 0`, `g₁ = g₂ = 0`, the rank defect of
///   `[f_x, f_p]`; `f_x` doubly bordered, solved through one sparse LU of a
///   once-bordered `f_x` per iteration): `located` means it converged.
///   [`Point::bp_test`] is `±1`, starting at `+1` and changing sign at every
///   detected branch point. Hopf points carry `ω` and the first Lyapunov
///   coefficient `l1` (Kuznetsov's formula as in the dense engine, the
///   eigenvectors by inverse iteration and all solves by sparse LUs; `None`
///   in matrix-free mode).
///
/// No `n × n` dense matrix is formed: the largest dense arrays are the
/// Krylov basis (`n ×` Krylov dimension) and vectors of length `n`.
///
/// [`SparseContinuation::matrix_free`] runs the same corrector, step control
/// and fold detection with GMRES on Jacobian–vector products instead of the
/// sparse LU (no eigenvalues, no fold system; see there).
pub struct SparseContinuation<'a, P: SparseProblem> {
    problem: &'a P,
    settings: ContinuationSettings,
    sparse: SparseSettings,
    weights: Weights<Dyn>,
    work: RefCell<Work<'a, P>>,
    last: Option<(Point<Dyn>, Sample)>,
    pending: Option<(Point<Dyn>, Sample)>,
    spectra: Vec<Option<Spectrum>>,
    ds: f64,
    steps: usize,
    bp_sign: f64,
    stop: Option<StopReason>,
    done: bool,
    /// The bordered LU's factorisation count right after the last accepted
    /// point's tangent: while it is unchanged, that factorisation (the
    /// point's `f_x`, `f_p`) starts the next chord iteration.
    tangent_stamp: Option<u64>,
}

impl<'a, P: SparseProblem> SparseContinuation<'a, P> {
    /// Start from a guess `(x0, p0)`: as [`crate::continuation::Continuation::new`]
    /// (Newton at fixed `p` with the sparse LU of `f_x`, then the tangent), with
    /// the sparse settings validated too.
    pub fn new(problem: &'a P, x0: &DVector<f64>, p0: f64, settings: ContinuationSettings, sparse: SparseSettings) -> Result<Self> {
        sparse.validate()?;
        Self::check_guess(problem, x0, p0, &settings)?;
        let work = Self::work(problem, x0, p0)?;
        Self::start_from_guess(problem, x0, p0, settings, sparse, work)
    }

    /// Start from a guess `(x0, p0)` in **matrix-free mode**: no Jacobian is
    /// formed; `f_x v` comes from one `Dual64` sweep of the residual in
    /// direction `v`, `f_p` from one sweep in `p`, and every bordered system
    /// `[[f_x, b], [cᵀ, d]] z = r` is solved by restarted GMRES
    /// ([`super::gmres()`]) preconditioned by `precond` (`≈ f_x⁻¹`, rebuilt
    /// as [`GmresSettings::rebuild_above`] says) through block elimination.
    ///
    /// No eigenvalues are computed in this mode: `settings.detect.stability`
    /// must be `false` (else [`ContinuationError::InvalidSettings`]), so
    /// Hopf and branch points are not detected; folds are detected by the
    /// sign change of `τ_p` and located by bracketing to `location_tol`
    /// (the minimally augmented fold system needs `f_xᵀ`, which forward-mode
    /// dual numbers do not give). [`Self::pattern`] is `None`, [`Self::n_colours`] 0.
    pub fn matrix_free(
        problem: &'a P,
        x0: &DVector<f64>,
        p0: f64,
        settings: ContinuationSettings,
        gmres: GmresSettings,
        precond: Box<dyn Preconditioner<P> + 'a>,
    ) -> Result<Self> {
        gmres.validate()?;
        if settings.detect.stability {
            return Err(ContinuationError::InvalidSettings {
                field: "detect.stability",
                reason: "must be false in matrix-free mode: it computes no eigenvalues (stability, Hopf and branch points need the sparse LU path)".into(),
            });
        }
        Self::check_guess(problem, x0, p0, &settings)?;
        let work = Work { solver: Backend::Free(MatrixFreeSolver::new(problem, precond, gmres)), shifted: None, warm: Warm::default(), complex: None };
        Self::start_from_guess(problem, x0, p0, settings, SparseSettings::default(), work)
    }

    /// The checks of a start guess: settings, dimension, finiteness, `p` range.
    fn check_guess(problem: &P, x0: &DVector<f64>, p0: f64, settings: &ContinuationSettings) -> Result<()> {
        settings.validate()?;
        let n = problem.dim().0;
        if n == 0 || x0.nrows() != n {
            return Err(ContinuationError::DimensionMismatch { expected: n.max(1), got: x0.nrows() });
        }
        if !p0.is_finite() || x0.iter().any(|v| !v.is_finite()) {
            return Err(ContinuationError::NonFinite { context: "start point" });
        }
        if p0 < settings.p_min || p0 > settings.p_max {
            return Err(ContinuationError::InvalidSettings {
                field: "p_min/p_max",
                reason: format!("start parameter {p0} lies outside [p_min, p_max]"),
            });
        }
        Ok(())
    }

    fn start_from_guess(problem: &'a P, x0: &DVector<f64>, p0: f64, settings: ContinuationSettings, sparse: SparseSettings, work: Work<'a, P>) -> Result<Self> {
        let weights = Weights::new(problem.state_weights(), Dyn(problem.dim().0), settings.theta)?;
        let mut me = Self::empty(problem, settings, sparse, weights, work);
        let c = me.correct_fixed_p(x0, p0)?;
        let moved = me.weights.norm(&(&c.x - x0), 0.0);
        if moved > me.settings.max_start_correction {
            let residual = max_abs(&problem.residual(x0, p0));
            return Err(ContinuationError::StartOffBranch { p: p0, residual });
        }
        let zero = DVector::zeros(x0.nrows());
        let (mut tx, mut tp) = me.tangent(&c.lin, &zero, 1.0)?;
        let sign = me.settings.direction.sign();
        tx *= sign;
        tp *= sign;
        me.start_with(c, tx, tp)?;
        Ok(me)
    }

    /// Start from a point on the branch with a direction (no correction at
    /// fixed `p`): as [`crate::continuation::Continuation::from_start`].
    pub fn from_start(problem: &'a P, start: &StartPoint<Dyn>, settings: ContinuationSettings, sparse: SparseSettings) -> Result<Self> {
        settings.validate()?;
        sparse.validate()?;
        let n = problem.dim().0;
        for v in [&start.x, &start.tangent_x] {
            if n == 0 || v.nrows() != n {
                return Err(ContinuationError::DimensionMismatch { expected: n.max(1), got: v.nrows() });
            }
        }
        if !start.p.is_finite() || !start.tangent_p.is_finite() || start.x.iter().chain(start.tangent_x.iter()).any(|v| !v.is_finite()) {
            return Err(ContinuationError::NonFinite { context: "start point" });
        }
        let weights = Weights::new(problem.state_weights(), Dyn(n), settings.theta)?;
        let work = Self::work(problem, &start.x, start.p)?;
        let mut me = Self::empty(problem, settings, sparse, weights, work);
        let lin = me.linearize(&start.x, start.p);
        if !Backend::<P>::is_finite(&lin) {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian at the start" });
        }
        let res = max_abs(lin.f());
        if !residual_ok_with(&me.work.borrow().solver, &lin, &start.x, start.p, &me.settings) {
            return Err(ContinuationError::StartOffBranch { p: start.p, residual: res });
        }
        let (tx, tp) = me.tangent(&lin, &start.tangent_x, start.tangent_p)?;
        me.start_with(Corr::at(start.x.clone(), start.p, lin), tx, tp)?;
        Ok(me)
    }

    fn work(problem: &P, x: &DVector<f64>, p: f64) -> Result<Work<'a, P>> {
        let solver = SparseSolver::for_problem(problem, x, p)?;
        let shifted = ShiftedLu::new(&solver.pattern)?;
        Ok(Work { solver: Backend::Lu(solver), shifted: Some(shifted), warm: Warm::default(), complex: None })
    }

    fn empty(problem: &'a P, settings: ContinuationSettings, sparse: SparseSettings, weights: Weights<Dyn>, work: Work<'a, P>) -> Self {
        SparseContinuation {
            problem,
            ds: settings.ds,
            settings,
            sparse,
            weights,
            work: RefCell::new(work),
            last: None,
            pending: None,
            spectra: Vec::new(),
            steps: 0,
            bp_sign: 1.0,
            stop: None,
            done: false,
            tangent_stamp: None,
        }
    }

    fn start_with(&mut self, c: Corr, tx: DVector<f64>, tp: f64) -> Result<()> {
        self.tangent_stamp = Some(self.work.borrow().solver.count());
        let spec = if self.settings.detect.stability { Some(self.spectrum(&c.lin, self.sparse.nev, 1, Some((&tx, tp)))?) } else { None };
        let smp = Sample { c, tx, tp, spec };
        let pt = self.make_point(&smp, 0.0, 0, 0.0)?;
        self.pending = Some((pt, smp));
        Ok(())
    }

    /// The sparsity pattern of `f_x` in use (`None` in matrix-free mode).
    pub fn pattern(&self) -> Option<SparsityPattern> {
        match &self.work.borrow().solver {
            Backend::Lu(s) => Some(s.pattern.clone()),
            Backend::Free(_) => None,
        }
    }

    /// Number of colours of the column colouring (dual sweeps per Jacobian,
    /// plus one for `f_p`; 0 in matrix-free mode).
    pub fn n_colours(&self) -> usize {
        match &self.work.borrow().solver {
            Backend::Lu(s) => s.colouring.n_colours(),
            Backend::Free(_) => 0,
        }
    }

    /// The tracked spectra of the points yielded so far (index = step),
    /// with the radius and the certificate of each unstable count.
    pub fn spectra(&self) -> &[Option<Spectrum>] {
        &self.spectra
    }

    /// The settings in use.
    pub fn settings(&self) -> &ContinuationSettings {
        &self.settings
    }

    /// The step size that the next step will try.
    pub fn current_ds(&self) -> f64 {
        self.ds
    }

    /// Why the iteration stopped (`None` while it is still running).
    pub fn stop_reason(&self) -> Option<&StopReason> {
        if self.done || self.stop.is_some() {
            self.stop.as_ref()
        } else {
            None
        }
    }

    fn linearize(&self, x: &DVector<f64>, p: f64) -> Lin {
        self.work.borrow().solver.linearize(self.problem, x, p)
    }

    /// Newton at fixed `p` (the engine's corrector on the sparse solver).
    fn correct_fixed_p(&self, x0: &DVector<f64>, p: f64) -> Result<Corr> {
        let mut w = self.work.borrow_mut();
        match correct_fixed_p_with(&mut w.solver, self.problem, x0, p, &self.settings, &self.weights) {
            Err(ContinuationError::NewtonFailed { residual, .. }) => Err(ContinuationError::StartOffBranch { p, residual }),
            r => r,
        }
    }

    /// Unit tangent from `[[f_x, f_p], [W t_prev]] τ = (0, 1)`.
    fn tangent(&self, lin: &Lin, tx_prev: &DVector<f64>, tp_prev: f64) -> Result<(DVector<f64>, f64)> {
        unit_tangent_with(&mut self.work.borrow_mut().solver, lin, tx_prev, tp_prev, &self.weights)
    }

    /// The engine's corrector (chord, then Newton) on the sparse solver; the
    /// chord starts from the factorisation at `prev` (linearisation `prev_lin`)
    /// if it is still the solver's current one.
    fn correct(&self, prev_lin: &Lin, x_pred: &DVector<f64>, p_pred: f64, tx: &DVector<f64>, tp: f64) -> Result<Corr> {
        let mut w = self.work.borrow_mut();
        let factored = (self.tangent_stamp == Some(w.solver.count())).then_some(prev_lin);
        correct_arclength_with(&mut w.solver, self.problem, factored, x_pred, p_pred, tx, tp, &self.settings, &self.weights)
    }

    /// Newton on the hyperplane through the predictor, from `(x_start, p_start)`.
    #[allow(clippy::too_many_arguments)]
    fn correct_newton(&self, x_start: &DVector<f64>, p_start: f64, x_pred: &DVector<f64>, p_pred: f64, tx: &DVector<f64>, tp: f64) -> Result<Corr> {
        let mut w = self.work.borrow_mut();
        correct_arclength_from_with(&mut w.solver, self.problem, x_start, p_start, x_pred, p_pred, tx, tp, &self.settings, &self.weights)
    }

    /// The tracked eigenvalues at `lin`; `tangent` is `Some` when the bordered
    /// LU of the solver is the tangent's factorisation at `lin` (then it
    /// serves as `f_x⁻¹` for `σ = 0`).
    fn spectrum(&self, lin: &Lin, nev: usize, seed: u64, tangent: Option<(&DVector<f64>, f64)>) -> Result<Spectrum> {
        let req = EigenRequest {
            nev,
            shift: self.sparse.shift,
            tol: self.sparse.eig_tol,
            max_restarts: self.sparse.max_restarts,
            krylov_dim: self.sparse.krylov_dim,
            stability_tol: self.settings.stability_tol,
            stability_rounding: self.settings.stability_rounding,
            seed,
        };
        let mut w = self.work.borrow_mut();
        let Work { solver, shifted, warm, .. } = &mut *w;
        match (solver, shifted, lin) {
            (Backend::Lu(solver), Some(shifted), Lin::Lu(lin)) => {
                let bordered = tangent.map(|(tx, tp)| (solver.bordered(), tx.as_slice(), tp));
                rightmost(&solver.pattern, lin, shifted, bordered, &req, warm)
            }
            _ => Err(ContinuationError::EigenFailed { reason: "no eigenvalues in matrix-free mode".into() }),
        }
    }

    fn stability_of(spec: &Spectrum) -> Stability<Dyn> {
        let ev = DVector::from_vec(spec.eigenvalues.clone());
        Stability::with_counts(ev, spec.n_unstable, spec.n_unstable_complex, spec.threshold)
    }

    fn make_point(&self, smp: &Sample, arclength: f64, step: usize, ds: f64) -> Result<Point<Dyn>> {
        self.problem.validate(&smp.c.x, smp.c.p).map_err(ContinuationError::Domain)?;
        Ok(Point {
            x: smp.c.x.clone(),
            p: smp.c.p,
            tangent_x: smp.tx.clone(),
            tangent_p: smp.tp,
            arclength,
            step,
            ds,
            newton_iterations: smp.c.iterations,
            warnings: Vec::new(),
            bp_test: self.bp_sign,
            stability: smp.spec.as_ref().map(Self::stability_of),
            bifurcations: Vec::new(),
        })
    }

    fn advance(&mut self) -> Result<(Point<Dyn>, Sample)> {
        let s = self.settings.clone();
        let (prev, prev_smp) = self.last.clone().expect("advance is called after the start point");
        let cos_max = s.max_angle.cos();
        let mut ds = self.ds;
        loop {
            let x_pred = &prev.x + &prev.tangent_x * ds;
            let p_pred = prev.p + prev.tangent_p * ds;
            let attempt = self
                .correct(&prev_smp.c.lin, &x_pred, p_pred, &prev.tangent_x, prev.tangent_p)
                .and_then(|c| self.tangent(&c.lin, &prev.tangent_x, prev.tangent_p).map(|t| (c, t)));
            match attempt {
                Ok((c, (tx, tp))) => {
                    let cosang = self.weights.dot(&tx, tp, &prev.tangent_x, prev.tangent_p);
                    if cosang < cos_max && 0.5 * ds >= s.ds_min {
                        ds *= 0.5;
                        continue;
                    }
                    let iters = c.iterations;
                    self.tangent_stamp = Some(self.work.borrow().solver.count());
                    let spec = if s.detect.stability { Some(self.spectrum(&c.lin, self.sparse.nev, 1, Some((&tx, tp)))?) } else { None };
                    let mut smp = Sample { c, tx, tp, spec };
                    let mut prev_smp = prev_smp.clone();
                    self.confirm_counts(&mut prev_smp, &mut smp)?;
                    let bifs = self.detect(&prev, &prev_smp, &smp, ds)?;
                    let n_bp = bifs.iter().filter(|b| b.kind == BifurcationKind::BranchPoint).count();
                    if n_bp % 2 == 1 {
                        self.bp_sign = -self.bp_sign;
                    }
                    let mut pt = self.make_point(&smp, prev.arclength + ds, prev.step + 1, ds)?;
                    pt.bifurcations = bifs;
                    let mut next = ds;
                    if iters <= 3 {
                        next = (ds * s.step_growth).min(s.ds_max);
                    } else if iters as f64 >= 0.7 * s.newton_max_iter as f64 {
                        next = (0.5 * ds).max(s.ds_min);
                    }
                    self.ds = next;
                    return Ok((pt, smp));
                }
                Err(ContinuationError::NewtonFailed { .. } | ContinuationError::NonFinite { .. } | ContinuationError::SingularJacobian { .. }) => {
                    ds *= 0.5;
                    if ds < s.ds_min {
                        return Err(ContinuationError::StepCollapsed { p: prev.p, ds });
                    }
                }
                Err(e) => return Err(e),
            }
        }
    }

    /// When the unstable count changes, recompute both ends with twice the
    /// eigenvalues (another start vector) and keep the larger computation.
    fn confirm_counts(&self, a: &mut Sample, b: &mut Sample) -> Result<()> {
        let (Some(sa), Some(sb)) = (&a.spec, &b.spec) else { return Ok(()) };
        if sa.n_unstable == sb.n_unstable && sa.n_unstable_complex == sb.n_unstable_complex {
            return Ok(());
        }
        let nev = (2 * self.sparse.nev).min(self.sparse.nev_max.max(self.sparse.nev));
        if nev > sa.eigenvalues.len() {
            a.spec = Some(self.spectrum(&a.c.lin, nev, 7, None)?);
        }
        if nev > sb.eigenvalues.len() {
            b.spec = Some(self.spectrum(&b.c.lin, nev, 7, None)?);
        }
        Ok(())
    }

    /// Correction on the hyperplane through `prev + σ τ_prev` started from
    /// the interpolation of the bracket ends, and its test data.
    fn sample_at(&self, prev: &Point<Dyn>, sigma: f64, (sa, ta): (f64, &Sample), (sb, tb): (f64, &Sample), with_spectrum: bool) -> Result<Sample> {
        let lam = if sb != sa { (sigma - sa) / (sb - sa) } else { 0.0 };
        let xs = &ta.c.x + (&tb.c.x - &ta.c.x) * lam;
        let ps = ta.c.p + (tb.c.p - ta.c.p) * lam;
        let corr = |sg: f64| {
            let xp = &prev.x + &prev.tangent_x * sg;
            let pp = prev.p + prev.tangent_p * sg;
            self.correct_newton(&xs, ps, &xp, pp, &prev.tangent_x, prev.tangent_p)
        };
        let c = match corr(sigma) {
            Err(ContinuationError::SingularJacobian { .. }) => corr(sigma + 0.1 * self.settings.location_tol)?,
            r => r?,
        };
        let (tx, tp, factored) = match self.tangent(&c.lin, &prev.tangent_x, prev.tangent_p) {
            Ok((tx, tp)) => (tx, tp, true),
            Err(ContinuationError::SingularJacobian { .. }) => (prev.tangent_x.clone(), prev.tangent_p, false),
            Err(e) => return Err(e),
        };
        let nev = ta.spec.as_ref().map(|s| s.eigenvalues.len()).unwrap_or(self.sparse.nev).max(self.sparse.nev);
        let spec = if with_spectrum { Some(self.spectrum(&c.lin, nev, 1, factored.then_some((&tx, tp)))?) } else { None };
        Ok(Sample { c, tx, tp, spec })
    }

    fn detect(&self, prev: &Point<Dyn>, e0: &Sample, e1: &Sample, ds: f64) -> Result<Vec<Bifurcation<Dyn>>> {
        let s = &self.settings;
        let mut out = Vec::new();
        let fold = s.detect.fold && e0.tp * e1.tp < 0.0;
        let (mut hopf_ref, mut real_cross) = (None, false);
        if let (Some(s0), Some(s1)) = (&e0.spec, &e1.spec) {
            let du = s1.n_unstable as i64 - s0.n_unstable as i64;
            let dc = s1.n_unstable_complex as i64 - s0.n_unstable_complex as i64;
            if s.detect.hopf && dc.abs() == 2 && du == dc {
                // the crossing pair: the stable pair with the largest real part
                // on one side, the unstable pair with the smallest on the other
                let (before, after) = if dc > 0 { (s0, s1) } else { (s1, s0) };
                let stable = crossing_pair(&before.eigenvalues, |l| l.re <= before.threshold, true);
                let unstable = crossing_pair(&after.eigenvalues, |l| l.re > after.threshold, false);
                if let (Some(l0), Some(l1)) = (stable, unstable) {
                    hopf_ref = Some(0.5 * (l0.im + l1.im));
                }
            }
            real_cross = (du - dc).abs() == 1;
        }
        let bp = s.detect.branch_point && real_cross && !fold;
        let tol = s.location_tol;
        let unstable = |sm: &Sample| sm.spec.as_ref().map(|st| st.n_unstable);
        // estimated error of a bracketed point: the bracket width along the tangent
        let finish = |kind: BifurcationKind, sigma: f64, value: f64, located: bool, width: f64, smp: Sample, hopf: Option<HopfInfo>| {
            let (smp_tx_max, smp_tp_abs) = (smp.tx.amax(), smp.tp.abs());
            Bifurcation {
            kind,
            located,
            location_error: width,
            p: smp.c.p,
            x: smp.c.x,
            tangent_x: smp.tx,
            tangent_p: smp.tp,
            arclength: prev.arclength + sigma,
            step: prev.step,
            eigenvalues: smp.spec.map(|st| DVector::from_vec(st.eigenvalues)),
            unstable_before: unstable(e0),
            unstable_after: unstable(e1),
            test_value: value,
            accuracy: Accuracy { x: width * smp_tx_max, p: width * smp_tp_abs },
            hopf,
        }
        };
        if fold {
            let g = |sg: f64, a: (f64, &Sample), b: (f64, &Sample)| self.sample_at(prev, sg, a, b, false).map(|sm| (sm.tp, sm));
            let loc = illinois(g, 0.0, e0.tp, e0.clone(), ds, e1.tp, e1.clone(), tol);
            let mut smp = loc.data;
            let lin = smp.c.lin.clone();
            smp.spec = None;
            let mut b = finish(BifurcationKind::Fold, loc.sigma, loc.value, loc.located, loc.width, smp, None);
            // the defining system: Newton on the minimally augmented fold system
            // (not in matrix-free mode: the fold system needs transposed solves)
            let mut w = self.work.borrow_mut();
            let refined = match &mut w.solver {
                Backend::Lu(_) => refine_fold_with(&mut w.solver, self.problem, &mut b, ds, s, &self.weights),
                Backend::Free(_) => None,
            };
            drop(w);
            if s.detect.stability {
                let spec = self.spectrum(refined.as_ref().unwrap_or(&lin), self.sparse.nev, 1, None)?;
                b.eigenvalues = Some(DVector::from_vec(spec.eigenvalues));
            }
            out.push(b);
        }
        if bp {
            // the real eigenvalue that crosses: the (r + 1)-th largest real
            // one, with r the smaller count of unstable real eigenvalues
            let r = match (&e0.spec, &e1.spec) {
                (Some(a), Some(b)) => (a.n_unstable - a.n_unstable_complex).min(b.n_unstable - b.n_unstable_complex),
                _ => 0,
            };
            let val = move |sm: &Sample| sm.spec.as_ref().and_then(|st| nth_real(&st.eigenvalues, r)).unwrap_or(f64::NAN);
            let (g0, g1) = (val(e0), val(e1));
            if g0 * g1 < 0.0 {
                let g = |sg: f64, a: (f64, &Sample), b: (f64, &Sample)| self.sample_at(prev, sg, a, b, true).map(|sm| (val(&sm), sm));
                let loc = illinois(g, 0.0, g0, e0.clone(), ds, g1, e1.clone(), tol);
                let smp = loc.data;
                // the continued branch's tangent, interpolated (the bordered
                // solve next to the branch point gives the crossing direction)
                let lam = if ds > 0.0 { (loc.sigma / ds).clamp(0.0, 1.0) } else { 0.0 };
                let tx = &e0.tx * (1.0 - lam) + &e1.tx * lam;
                let tp = e0.tp * (1.0 - lam) + e1.tp * lam;
                let nrm = self.weights.norm(&tx, tp);
                let smp = if nrm.is_finite() && nrm > 0.0 { Sample { tx: tx / nrm, tp: tp / nrm, ..smp } } else { smp };
                let mut b = finish(BifurcationKind::BranchPoint, loc.sigma, loc.value, loc.located, loc.width, smp, None);
                // the defining system: Newton on the minimally augmented
                // branch point system (sparse LU backend)
                let mut w = self.work.borrow_mut();
                let refined = match &mut w.solver {
                    Backend::Lu(_) => refine_branch_point_with(&mut w.solver, self.problem, &mut b, ds, s, &self.weights),
                    Backend::Free(_) => None,
                };
                drop(w);
                if let Some(bp) = refined {
                    let spec = self.spectrum(&bp.lin, self.sparse.nev, 1, None)?;
                    b.eigenvalues = Some(DVector::from_vec(spec.eigenvalues));
                }
                out.push(b);
            }
        }
        if let Some(wref) = hopf_ref {
            let re_crit = |sm: &Sample| sm.spec.as_ref().and_then(|st| critical_pair(&st.eigenvalues, Some(wref))).map(|l| l.re).unwrap_or(f64::NAN);
            let (g0, g1) = (re_crit(e0), re_crit(e1));
            if g0 * g1 < 0.0 {
                let g = |sg: f64, a: (f64, &Sample), b: (f64, &Sample)| self.sample_at(prev, sg, a, b, true).map(|sm| (re_crit(&sm), sm));
                let loc = illinois(g, 0.0, g0, e0.clone(), ds, g1, e1.clone(), tol);
                let lam = loc.data.spec.as_ref().and_then(|st| critical_pair(&st.eigenvalues, Some(wref)));
                if let Some(lam) = lam {
                    // the defining system from the bracketed point: `located`
                    // only if its Newton iteration converged inside the step
                    let (sigma, value, located, width, smp, omega) = match self.hopf_system(prev, &loc.data, lam.im.abs(), ds) {
                        Some((sg, smp, acc, om)) => (sg, 0.0, true, acc, smp, om),
                        None => (loc.sigma, loc.value, false, loc.width, loc.data, lam.im.abs()),
                    };
                    let l1 = self.first_lyapunov(&smp.c, omega);
                    let info = HopfInfo { omega, l1, criticality: l1.map(criticality_of) };
                    out.push(finish(BifurcationKind::Hopf, sigma, value, located, width, smp, Some(info)));
                }
            }
        }
        out.sort_by(|a, b| a.arclength.total_cmp(&b.arclength));
        Ok(out)
    }

    /// Newton on the Hopf defining system (sparse LU backend) from a
    /// bracketed point `start` with frequency `omega`: the arclength `σ` of
    /// the solution along the step after `prev` (`None` unless inside
    /// `[0, ds]` up to a margin), its sample, the last update and `ω`.
    fn hopf_system(&self, prev: &Point<Dyn>, start: &Sample, omega: f64, ds: f64) -> Option<(f64, Sample, f64, f64)> {
        let h = {
            let mut w = self.work.borrow_mut();
            let Work { solver, complex, .. } = &mut *w;
            let Backend::Lu(solver) = solver else { return None };
            if complex.is_none() {
                *complex = ComplexShiftedLu::new(&solver.pattern).ok();
            }
            sparse_locate_hopf(self.problem, &solver.pattern, &solver.colouring, &start.c.x, start.c.p, omega, &HopfSettings::default(), complex.as_mut()?).ok()?
        };
        let sigma = self.weights.dot(&prev.tangent_x, prev.tangent_p, &(&h.x - &prev.x), h.p - prev.p);
        let margin = 1e-6 * ds.abs() + 10.0 * self.settings.location_tol;
        if !(sigma >= -margin && sigma <= ds + margin) {
            return None;
        }
        let lin = self.linearize(&h.x, h.p);
        let (tx, tp) = self.tangent(&lin, &prev.tangent_x, prev.tangent_p).ok()?;
        let nev = start.spec.as_ref().map(|s| s.eigenvalues.len()).unwrap_or(self.sparse.nev).max(self.sparse.nev);
        let spec = self.spectrum(&lin, nev, 1, Some((&tx, tp))).ok()?;
        let c = Corr { iterations: h.iterations, ..Corr::at(h.x, h.p, lin) };
        Some((sigma, Sample { c, tx, tp, spec: Some(spec) }, h.accuracy, h.omega))
    }

    /// `l1` at a corrected point with critical eigenvalues `±iω` (sparse LU
    /// backend; `None` in matrix-free mode or when it fails).
    fn first_lyapunov(&self, c: &Corr, omega: f64) -> Option<f64> {
        let mut w = self.work.borrow_mut();
        let Work { solver, shifted, complex, .. } = &mut *w;
        let (Backend::Lu(solver), Some(shifted), Lin::Lu(lin)) = (solver, shifted, &c.lin) else { return None };
        if complex.is_none() {
            *complex = ComplexShiftedLu::new(&solver.pattern).ok();
        }
        sparse_first_lyapunov(self.problem, &solver.pattern, lin, &c.x, c.p, omega, shifted, complex.as_mut()?).ok()
    }

    /// Compute the next point (same as [`Iterator::next`]).
    pub fn next_point(&mut self) -> Option<Result<Point<Dyn>>> {
        if self.done {
            return None;
        }
        if let Some((pt, smp)) = self.pending.take() {
            self.spectra.push(smp.spec.clone());
            self.last = Some((pt.clone(), smp));
            return Some(Ok(pt));
        }
        if self.stop.is_some() {
            self.done = true;
            return None;
        }
        match self.advance() {
            Ok((pt, smp)) => {
                self.steps += 1;
                if pt.p < self.settings.p_min || pt.p > self.settings.p_max {
                    self.stop = Some(StopReason::ParameterBound);
                } else if self.steps >= self.settings.max_steps {
                    self.stop = Some(StopReason::MaxSteps);
                }
                self.spectra.push(smp.spec.clone());
                self.last = Some((pt.clone(), smp));
                Some(Ok(pt))
            }
            Err(e) => {
                self.stop = Some(StopReason::Error(e.clone()));
                self.done = true;
                Some(Err(e))
            }
        }
    }

    /// Run to the end and collect the branch (as [`crate::continuation::Continuation::run`]).
    pub fn run(mut self) -> Branch<Dyn> {
        let mut points = Vec::new();
        let mut bifurcations = Vec::new();
        while let Some(r) = self.next_point() {
            match r {
                Ok(pt) => {
                    bifurcations.extend(pt.bifurcations.iter().cloned());
                    points.push(pt);
                }
                Err(_) => break,
            }
        }
        Branch { points, bifurcations, warnings: Vec::new(), stop_reason: self.stop.clone().unwrap_or(StopReason::MaxSteps) }
    }
}

impl<P: SparseProblem> Iterator for SparseContinuation<'_, P> {
    type Item = Result<Point<Dyn>>;
    fn next(&mut self) -> Option<Self::Item> {
        self.next_point()
    }
}

/// The tracked eigenvalue with `Im λ > 0` closest to `ω_ref` in imaginary
/// part (or closest to the axis if `None`).
fn critical_pair(ev: &[Complex<f64>], omega_ref: Option<f64>) -> Option<Complex<f64>> {
    let mut best: Option<(f64, Complex<f64>)> = None;
    for l in ev {
        if l.im > 0.0 && l.im.abs() > 1e-9 * (1.0 + l.norm()) {
            let key = match omega_ref {
                Some(w) => (l.im - w).abs(),
                None => l.re.abs(),
            };
            if best.is_none_or(|(k, _)| key < k) {
                best = Some((key, *l));
            }
        }
    }
    best.map(|(_, l)| l)
}

/// Among the tracked non-real eigenvalues with `Im λ > 0` satisfying `keep`,
/// the one with the largest (`largest = true`) or smallest real part.
fn crossing_pair(ev: &[Complex<f64>], keep: impl Fn(&Complex<f64>) -> bool, largest: bool) -> Option<Complex<f64>> {
    let c = ev.iter().filter(|l| l.im > 0.0 && l.im.abs() > 1e-9 * (1.0 + l.norm()) && keep(l)).copied();
    if largest {
        c.max_by(|a, b| a.re.total_cmp(&b.re))
    } else {
        c.min_by(|a, b| a.re.total_cmp(&b.re))
    }
}

/// The `r`-th (from 0) largest real tracked eigenvalue.
fn nth_real(ev: &[Complex<f64>], r: usize) -> Option<f64> {
    let mut re: Vec<f64> = ev.iter().filter(|l| l.im.abs() <= 1e-9 * (1.0 + l.norm())).map(|l| l.re).collect();
    re.sort_by(|a, b| b.total_cmp(a));
    re.get(r).copied()
}
