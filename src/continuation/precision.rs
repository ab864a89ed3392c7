//! Unstable counts at the noise level of the computed spectrum.
//!
//! The real part of an eigenvalue near the imaginary axis can be far below
//! the noise of the Jacobian it is computed from. On the swimmer's
//! first-principles helical branch continued in `ln ω` the weak pair's real
//! part is `−C/ω²` (`−7.2e-9` at `ω = 4.4e4`, `α = 1`). The spectrum of the
//! continued point, in the orientation chart the run is in, gave `−1.9e-5`
//! there (and `+2.9e-6` at `ω = 9214`, `α = 0.05`: `n_unstable = 2`); the
//! same physical point in a chart centred at it gives `−9.1e-9`, and three
//! more Newton updates there (updates of `1e-12`) or a relative perturbation
//! of `4 ε` of `f_x`'s entries move that by about `2e-9`, the rounding
//! threshold's size. So neither the point's convergence nor the eigenvalue
//! solver is the source, but the Jacobian as evaluated off its chart's
//! centre, and nothing inside the engine sees a chart.

//! Where a point's spectrum has an eigenvalue with `|Re λ| ≤`
//! [`NEAR_FLOOR`]` · ρ` (`ρ` the spectral radius), the real parts' noise is
//! measured ([`noise_level`]); eigenvalues whose real part lies within it are
//! counted as at the previous point (neither newly stable nor newly
//! unstable), and the step gets a [`BranchWarning::Precision`] with the
//! noise as its `floor`.

use super::derivatives::linearize;
use super::detection::BranchWarning;
use super::linalg::{Lu, Weights};
use super::point::{BifurcationKind, Point};
use super::problem::{DimAllocator, Problem};
use super::settings::ContinuationSettings;
use super::stability::{im_floor, is_complex, stability_for};
use nalgebra::{Complex, DefaultAllocator, OVector};

/// An eigenvalue with `|Re λ| ≤ NEAR_FLOOR · ρ` (`ρ` the spectral radius)
/// is near the spectrum's floor: its noise is measured. `1e-8 ρ` is
/// `4.5e7 ε ρ`; the swimmer's continued Jacobian carries errors of up to
/// `2e-10 ρ` (`9e5 ε ρ`) in the weak pair's real part (`1.9e-5` at
/// `ω = 4.4e4`, `ρ ≈ 2ω`), and the check starts at `ω ≈ 1000` there.
pub const NEAR_FLOOR: f64 = 1e-8;

/// The measured noise is this many times the largest spread of the real
/// parts over the re-evaluations of [`noise_level`].
pub(crate) const NOISE_FACTOR: f64 = 8.0;

/// Re-evaluations of `f_x` along the tangent in [`noise_level`] (and for
/// the Hopf test's rounding level in detection).
pub(crate) const NOISE_SAMPLES: usize = 8;

/// Spectra of `f_x` at `NOISE_SAMPLES` points `z + k h τ` (`k = 1..`),
/// `h = min(1e-9 (1 + ‖z‖_w), cap)`: a few `1e-9` along the tangent, a new
/// rounding pattern of `f` and `f_x` rather than a move along the branch.
/// Samples whose eigenvalues fail are skipped.
pub(crate) fn resampled_spectra<P: Problem>(
    problem: &P,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
    (x, p): (&OVector<f64, P::N>, f64),
    (tx, tp): (&OVector<f64, P::N>, f64),
    cap: f64,
) -> Vec<OVector<Complex<f64>, P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let h0 = (1e-9 * (1.0 + w.norm(x, p))).min(cap);
    (1..=NOISE_SAMPLES)
        .filter_map(|k| {
            let h = k as f64 * h0;
            let lin = linearize(problem, &(x + tx * h), p + tp * h);
            stability_for(&lin.fx, s).ok().and_then(|st| st.into_eigenvalues().ok())
        })
        .collect()
}

/// The noise of the real parts of the eigenvalues `near` (indices into
/// `ev`, the spectrum at the point `pt`): [`NOISE_FACTOR`] times the largest
/// change of the real part of the nearest eigenvalue over the spectra after
/// one more Newton update at fixed `p` (the point's own convergence error)
/// and at the re-evaluations of [`resampled_spectra`] (the rounding of `f`
/// and `f_x`); `0` if none can be computed.
fn noise_level<P: Problem>(
    problem: &P,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
    pt: &Point<P::N>,
    ev: &OVector<Complex<f64>, P::N>,
    near: &[usize],
) -> f64
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let mut spectra = resampled_spectra(problem, s, w, (&pt.x, pt.p), (&pt.tangent_x, pt.tangent_p), 1e-4 * pt.ds.abs().max(f64::MIN_POSITIVE));
    let lin = linearize(problem, &pt.x, pt.p);
    if let Ok(lu) = Lu::new(lin.fx.clone(), "f_x at a point near its spectral floor") {
        let x1 = &pt.x - lu.solve(&lin.f);
        if x1.iter().all(|v| v.is_finite()) {
            if let Some(ev) = stability_for(&linearize(problem, &x1, pt.p).fx, s).ok().and_then(|st| st.into_eigenvalues().ok()) {
                spectra.push(ev);
            }
        }
    }
    let mut spread = 0.0f64;
    for sp in &spectra {
        for &i in near {
            let l = ev[i];
            if let Some(m) = sp.iter().min_by(|a, b| (*a - l).norm().total_cmp(&(*b - l).norm())) {
                spread = spread.max((m.re - l.re).abs());
            }
        }
    }
    NOISE_FACTOR * spread
}

/// Count the unstable eigenvalues of the new point `pt` (after `prev`) at
/// the noise level of its spectrum (see the module documentation): when an
/// eigenvalue's real part lies within the measured noise, `pt`'s counts are
/// set to the resolved ones (`Re λ >` noise) plus, of the unresolved ones, as
/// many as `prev` counted beyond its resolved ones, and the step's
/// [`BranchWarning::Precision`] is returned (`kind` [`BifurcationKind::Hopf`]
/// if an unresolved eigenvalue is non-real, else [`BifurcationKind::Fold`];
/// `value` the largest unresolved `|Re λ|`, `floor` the noise). `None` (and
/// `pt` unchanged) when nothing is near the floor or everything is resolved.
pub(crate) fn count_at_noise_level<P: Problem>(
    problem: &P,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
    prev: &Point<P::N>,
    pt: &mut Point<P::N>,
) -> Option<BranchWarning>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let st = pt.stability.as_ref()?;
    let prev_st = prev.stability.as_ref()?;
    // Counts from the characteristic polynomial (Routh–Hurwitz, n = 4) were
    // taken only where its guard holds: the shifted determinant and the
    // Hurwitz determinant Δ₃ = Π(λᵢ + λⱼ) are above 1e-8 of their Hadamard
    // bounds, which puts every real eigenvalue at least 1e-8 ρ from the
    // threshold and every complex pair's real part above 2e-8 ρ: nothing is
    // near the floor there.
    if st.from_characteristic_polynomial() {
        return None;
    }
    let ev = st.eigenvalues().ok()?.clone();
    let rho = ev.iter().fold(0.0f64, |m, l| m.max(l.norm()));
    // an eigenvalue within the rounding threshold is stable by that rule already
    let near: Vec<usize> = (0..ev.len()).filter(|&i| ev[i].re.abs() > st.threshold && ev[i].re.abs() <= NEAR_FLOOR * rho).collect();
    if near.is_empty() {
        return None;
    }
    let noise = noise_level(problem, s, w, pt, &ev, &near).max(st.threshold);
    let floor = im_floor(&ev);
    let unresolved: Vec<usize> = (0..ev.len()).filter(|&i| ev[i].re.abs() <= noise).collect();
    if unresolved.is_empty() || noise <= st.threshold {
        return None;
    }
    let resolved = ev.iter().filter(|l| l.re > noise).count();
    let resolved_c = ev.iter().filter(|l| l.re > noise && is_complex(l, floor)).count();
    let open_c = unresolved.iter().filter(|&&i| is_complex(&ev[i], floor)).count();
    let n = resolved + unresolved.len().min(prev_st.n_unstable.saturating_sub(resolved));
    let nc = (resolved_c + open_c.min(prev_st.n_unstable_complex.saturating_sub(resolved_c))).min(n);
    let value = unresolved.iter().fold(0.0f64, |m, &i| m.max(ev[i].re.abs()));
    if let Some(st) = pt.stability.as_mut() {
        st.n_unstable = n;
        st.n_unstable_complex = nc;
        st.stable = n == 0;
    }
    Some(BranchWarning::Precision {
        step: prev.step,
        kind: if open_c > 0 { BifurcationKind::Hopf } else { BifurcationKind::Fold },
        arclength: prev.arclength,
        width: pt.arclength - prev.arclength,
        p_from: prev.p,
        p_to: pt.p,
        value,
        floor: noise,
    })
}
