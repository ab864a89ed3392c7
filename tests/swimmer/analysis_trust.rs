//! Trustworthy answers of the closed forms and the swimmer analysis over the
//! whole parameter range: root acceptance at large omega, the Hopf step-out
//! against an independent computation, extreme parameters.

use nalgebra::{Complex, Matrix4, Vector4};
use nanoswim::branches::{helical_at, BranchKind, HelicalClosedForm, Twin};
use nanoswim::model::chart::euler_zxz;
use nanoswim::model::{ExpChart, ModelVariant, Params, Swimmer};

fn simplified(alpha: f64, variant: ModelVariant) -> Swimmer {
    Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), variant).unwrap()
}

/// The model's equilibrium residual `g = F - R_rot (omega n, 0)` at an Euler
/// state, and the scale of its terms (`|F| + omega |R_rot| |n|`).
fn model_g(sw: &Swimmer, qa: &Vector4<f64>, omega: f64) -> (f64, f64) {
    let q = euler_zxz(qa[0], qa[1], qa[2]);
    let rr = sw.resistance(qa[3]).unwrap();
    let g = sw.body_rhs_at(&rr, &q, qa[3], omega);
    let rot = sw.rotation_coupling(&rr, qa[3]);
    let scale = 1.0 + sw.params().alpha * qa[3].abs() + omega * rot.amax();
    (g.amax(), scale)
}

#[test]
fn helical_roots_found_at_every_large_omega() {
    // issue: {1+-} missing at ~40 % of omega above 50-80 (residual at rounding rejected)
    for variant in ModelVariant::ALL {
        for alpha in [0.3, 1.0, 4.0] {
            let sw = simplified(alpha, variant);
            for k in 0..=120 {
                let omega = 20.0 * 10f64.powf(2.0 * k as f64 / 120.0); // 20 .. 2000
                let found = helical_at(&sw, omega).unwrap();
                for twin in Twin::BOTH {
                    let (_, p) = found
                        .iter()
                        .find(|(kind, _)| *kind == BranchKind::Helical { index: 1, twin })
                        .unwrap_or_else(|| panic!("{variant:?} alpha {alpha} omega {omega}: no {{1{}}}", twin.symbol()));
                    assert!((p.omega - omega).abs() <= 1e-10 * omega, "{variant:?} alpha {alpha}: omega {} vs {omega}", p.omega);
                    let (g, scale) = model_g(&sw, &p.qa, omega);
                    assert!(g <= 1e-12 * scale, "{variant:?} alpha {alpha} omega {omega}: |g| {g:e} vs scale {scale:e}");
                }
            }
        }
    }
}

/// Jacobian of the regular-chart field at the closed-form state (num-dual
/// sweeps of the field, chart centred at the state), for the independent checks.
fn dual_jacobian(sw: &Swimmer, delta: f64, twin: Twin) -> (f64, Matrix4<f64>) {
    let cf = HelicalClosedForm::<f64>::new(sw, delta, twin).unwrap();
    let q = cf.state();
    let chart = ExpChart::new(euler_zxz(q[0], q[1], q[2]));
    let s = sw.with_omega(cf.omega()).unwrap();
    let (_, j): (Vector4<f64>, Matrix4<f64>) = num_dual::jacobian(|x| s.regular_field(&chart, &x).unwrap(), &Vector4::new(0.0, 0.0, 0.0, delta));
    (cf.omega(), j)
}

fn sorted_eigs(j: &Matrix4<f64>) -> Vec<Complex<f64>> {
    let mut v: Vec<Complex<f64>> = j.complex_eigenvalues().iter().copied().collect();
    v.sort_by(|a, b| b.re.total_cmp(&a.re));
    v
}

/// Independent Hopf step-out of the printed model's stable helical branch:
/// closed-form branch in delta from the junction with tumbling towards
/// larger omega, eigenvalues of the num-dual Jacobian, first sign change of
/// the largest real part, bisection in delta. `None` if the first crossing is
/// real (a fold) or there is none below omega = 1e4; `Some((omega, |Im|))` otherwise.
fn independent_hopf(sw: &Swimmer) -> Option<(f64, f64)> {
    let d0 = nanoswim::branches::omega_0(sw).unwrap().delta;
    let top = |d: f64| {
        let (w, j) = dual_jacobian(sw, d, Twin::Plus);
        (w, sorted_eigs(&j)[0])
    };
    let mut prev = d0 * (1.0 - 1e-3);
    if top(prev).1.re > 0.0 {
        return None; // born unstable
    }
    loop {
        let d = prev * 0.995;
        let (w, e) = top(d);
        if w > 1e4 {
            return None;
        }
        if e.re > 0.0 {
            if e.im == 0.0 {
                return None;
            }
            let (mut lo, mut hi) = (d, prev); // Re > 0 at lo (larger omega), < 0 at hi
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid == lo || mid == hi {
                    break;
                }
                if top(mid).1.re > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let (w, e) = top(0.5 * (lo + hi));
            return Some((w, e.im.abs()));
        }
        prev = d;
    }
}

#[test]
fn printed_hopf_step_out_located_for_alpha_scan() {
    use nanoswim::analysis::{bifurcation_diagram, DiagramSettings, StepOut};
    let mut tested = 0;
    for k in 0..60 {
        let alpha = 0.01 * 1000f64.powf(k as f64 / 59.0); // 0.01 .. 10
        let sw = simplified(alpha, ModelVariant::PaperPrinted);
        let Some((w_ref, im_ref)) = independent_hopf(&sw) else { continue };
        let d = bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap();
        match d.step_out {
            StepOut::Hopf { omega, imag, located, accuracy, .. } => {
                assert!(located, "alpha {alpha}: Hopf not located");
                assert!((omega - w_ref).abs() <= 1e-9 * w_ref, "alpha {alpha}: Hopf at {omega} vs independent {w_ref}");
                assert!(accuracy <= 1e-9 * w_ref, "alpha {alpha}: accuracy {accuracy:e}");
                assert!((imag - im_ref).abs() <= 1e-6 * im_ref, "alpha {alpha}: |Im| {imag} vs {im_ref}");
            }
            ref s => panic!("alpha {alpha}: step-out {s:?}, independent Hopf at {w_ref}"),
        }
        tested += 1;
    }
    assert!(tested >= 50, "only {tested} alphas with a Hopf step-out");
}

fn summary(alpha: f64, eta: f64, h: f64, variant: ModelVariant) -> nanoswim::report::Summary {
    let sw = Swimmer::new(Params::slender(alpha, 1.0, eta, h).unwrap(), variant).unwrap();
    nanoswim::report::summarize(&sw, &nanoswim::report::Resolution::default()).unwrap()
}

#[test]
fn printed_hopf_reproducers() {
    // issue: 26.4552 (alpha 0.266) and 25.228 (alpha 0.25) were mislocated;
    // values from an independent complex-step Jacobian refined by bisection
    for (alpha, w) in [(0.266, 26.443459), (0.25, 25.322999)] {
        let s = summary(alpha, 1.0, 0.0, ModelVariant::PaperPrinted);
        let so = s.step_out.expect("step-out");
        assert_eq!(so.kind, "hopf");
        assert!(so.located);
        assert!((so.omega - w).abs() <= 1e-6, "alpha {alpha}: {} vs {w}", so.omega);
    }
    // beyond the continuation bound 100: found by the closed-form search
    let s = summary(2.0, 1.0, 0.0, ModelVariant::PaperPrinted);
    let so = s.step_out.expect("alpha 2 printed: Hopf at 169.13");
    assert_eq!(so.kind, "hopf");
    assert!((so.omega - 169.13).abs() < 0.005, "{}", so.omega);
    let w_ref = independent_hopf(&simplified(2.0, ModelVariant::PaperPrinted)).unwrap().0;
    assert!((so.omega - w_ref).abs() <= 1e-9 * w_ref);
}

#[test]
fn first_principles_search_reaches_asymptotic_regime() {
    // With the paper's slender-link drag the first-principles model never
    // steps out: the helical branch stays stable to the asymptotic regime.
    // alpha = 0.05 and 0.1 used to report a Hopf (omega 36433) and a fold
    // (omega 25536) at delta ~ 2e-4: rounding of the weak pair's real part
    // (~ -C/omega^2) against an unbalanced Jacobian of norm ~ omega^2/6.
    for k in 0..21 {
        let alpha = 0.01 * 10f64.powf(k as f64 / 5.0); // 0.01 .. 100
        let s = summary(alpha, 1.0, 0.0, ModelVariant::FirstPrinciples);
        assert!(s.step_out.is_none(), "alpha {alpha}: invented step-out {:?}", s.step_out);
        assert_eq!(s.search_reason, "asymptotic", "alpha {alpha}");
        assert!(s.search_limit >= 1e4, "alpha {alpha}: search limit {}", s.search_limit);
    }
}

/// The weak pair's real part at large omega, from the balanced Jacobian,
/// follows `-C/omega^2` with the `C` measured at omega ~ 300, where even the
/// unbalanced num-dual Jacobian resolves it (rounding 7e-12 against 1e-4).
#[test]
fn weak_pair_resolved_far_past_the_unbalanced_rounding_level() {
    use nanoswim::analysis::HelicalLinearization;
    for alpha in [0.05, 1.0] {
        let sw = simplified(alpha, ModelVariant::FirstPrinciples);
        let (w0, j0) = dual_jacobian(&sw, 0.019, Twin::Plus);
        let c0 = -w0 * w0 * sorted_eigs(&j0)[0].re;
        for d in [6e-4, 1.9e-4] {
            let l = HelicalLinearization::new(&sw, d, Twin::Plus).unwrap();
            let top = l.eigenvalues()[3].re;
            let c = -l.omega * l.omega * top;
            // the law's own correction between omega 300 and 3e4 is < 0.2 %
            assert!((c - c0).abs() <= 5e-3 * c0, "alpha {alpha} omega {}: C {c} vs {c0} at omega {w0}", l.omega);
            let unbalanced_floor = f64::EPSILON * l.jacobian.norm();
            if d < 2e-4 {
                // the unbalanced rounding level is above the real part here
                assert!(unbalanced_floor > 0.5 * top.abs(), "{unbalanced_floor:e} vs {top:e}");
            }
        }
    }
}


/// Brute-force maximum of |V_z| and |Delta z| over the closed-form branch
/// `{1+}` sampled densely in delta (uniform and clustered at the ends).
fn sampled_optima(sw: &Swimmer) -> (f64, f64) {
    let b = nanoswim::branches::helical_branch_by_delta(sw, 1, Twin::Plus, 20000).unwrap();
    let v = b.points.iter().map(|p| p.vz.abs()).fold(0.0, f64::max);
    let z = b.points.iter().map(|p| p.pitch.abs()).fold(0.0, f64::max);
    (v, z)
}

#[test]
fn extreme_parameters_answered_against_closed_forms() {
    // issue: alpha 20 and (alpha 1, eta 0.3) were refused, alpha <= 1e-3 had no v_max
    // alpha 1000 meets tumbling below delta = 1e-3 (the old scan limit of helical_components)
    for (alpha, eta) in [(20.0, 1.0), (1.0, 0.3), (1e-3, 1.0), (100.0, 1.0), (1000.0, 1.0)] {
        let s = summary(alpha, eta, 0.0, ModelVariant::FirstPrinciples);
        let sw = Swimmer::new(Params::slender(alpha, 1.0, eta, 0.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        let j = nanoswim::branches::omega_0(&sw).unwrap_or_else(|e| panic!("alpha {alpha} eta {eta}: {e}"));
        let w0 = s.omega_0.expect("omega_0");
        assert!((w0 - j.omega).abs() <= 1e-6 * j.omega, "alpha {alpha} eta {eta}: omega_0 {w0} vs {}", j.omega);
        let (v, _) = sampled_optima(&sw);
        let v_max = s.v_max.expect("v_max");
        // the optimum is at least the best sample and within the sampling error of it
        assert!(v_max >= v * (1.0 - 1e-12) && v_max <= v * (1.0 + 1e-4), "alpha {alpha} eta {eta}: v_max {v_max} vs sampled {v}");
    }
}

/// Issue values: at alpha = 0.05 the second tumbling state T2 has a branch
/// point at omega_b = 0.54150 (first principles) / 0.56108 (printed), where
/// a helical pair is born unstable with two real positive eigenvalues.
#[test]
fn second_tumbling_state_and_its_helical_pair() {
    use nanoswim::analysis::{bifurcation_diagram, DiagramSettings};
    for (variant, w_ref) in [(ModelVariant::FirstPrinciples, 0.54150), (ModelVariant::PaperPrinted, 0.56108)] {
        let s = summary(0.05, 1.0, 0.0, variant);
        let t2: Vec<_> = s.branch_points.iter().filter(|b| b.tumbling == 2).collect();
        assert_eq!(t2.len(), 1, "{variant:?}: {:?}", s.branch_points);
        assert!((t2[0].omega - w_ref).abs() <= 5e-6, "{variant:?}: T2 branch point {} vs {w_ref}", t2[0].omega);
        assert_eq!(t2[0].helical_unstable, Some(2));
        let d = bifurcation_diagram(&simplified(0.05, variant), &DiagramSettings::default()).unwrap();
        let pair: Vec<_> = d.helical.iter().filter(|h| h.from_tumbling == 2).collect();
        assert_eq!(pair.len(), 2, "both twins from T2");
        for h in pair {
            let p = &h.branch.points[0];
            let real_unstable = p.eigenvalues.iter().filter(|l| l.re > 0.0 && l.im == 0.0).count();
            assert_eq!(real_unstable, 2, "{variant:?}: eigenvalues {:?}", p.eigenvalues);
        }
    }
}

/// Every junction of a closed-form helical component with planar tumbling
/// (a root of the existence margin, `branches::helical_components`) is a
/// branch point the continuation located on one of the two tumbling states.
#[test]
fn every_closed_form_junction_is_a_diagram_branch_point() {
    let mut junctions = 0;
    for variant in [ModelVariant::FirstPrinciples, ModelVariant::PaperPrinted] {
        for k in 0..10 {
            let alpha = 0.01 * 1000f64.powf(k as f64 / 9.0); // 0.01 .. 10
            let sw = simplified(alpha, variant);
            let s = summary(alpha, 1.0, 0.0, variant);
            for c in nanoswim::branches::helical_components(&sw).unwrap() {
                for j in &c.junctions {
                    junctions += 1;
                    let near = s.branch_points.iter().map(|b| (b.omega - j.omega).abs()).fold(f64::INFINITY, f64::min);
                    assert!(near <= 1e-8 * j.omega, "{variant:?} alpha {alpha}: junction of component {} at omega {} not in {:?}", c.index, j.omega, s.branch_points);
                }
            }
        }
    }
    assert!(junctions >= 24, "{junctions} junctions");
}

/// Issue values at alpha = 0.05, h = 0.2 (printed): the family stable from
/// the lowest frequency has pitch_max 0.29880 at omega_z 0.3373; the step-out
/// and both optima are read from it.
#[test]
fn h_nonzero_optima_on_the_family_stable_from_rest() {
    let s = summary(0.05, 1.0, 0.2, ModelVariant::PaperPrinted);
    let (wz, pm) = (s.omega_z.unwrap(), s.pitch_max.unwrap());
    assert!((pm - 0.29880).abs() <= 5e-6, "pitch_max {pm}");
    assert!((wz - 0.3373).abs() <= 5e-5, "omega_z {wz}");
    let f = s.stable_helical.as_ref().unwrap();
    let lowest = f.points.iter().filter(|p| p.stable()).map(|p| p.omega).fold(f64::INFINITY, f64::min);
    let cd = s.conic.as_ref().unwrap();
    for g in cd.stable_families() {
        let l = g.branch.points.iter().filter(|p| p.stable()).map(|p| p.omega).fold(f64::INFINITY, f64::min);
        assert!(lowest <= l, "a family is stable from {l} < {lowest}");
    }
    // the speed optimum lies on the same family: its V_z there is the family's
    let wv = s.omega_v.unwrap();
    let near = f.points.iter().min_by(|a, b| (a.omega - wv).abs().total_cmp(&(b.omega - wv).abs())).unwrap();
    assert!((near.vz.abs() - s.v_max.unwrap()).abs() <= 0.02 * s.v_max.unwrap());
}

/// Issue: at alpha = 1e-4 the closed-form pitch optimum was 8.9e-5 at
/// omega 3.92 while the continued branch reaches 0.137 near omega 1.6e-3:
/// the gap between helical components 1 and 2 (3.5e-4 wide in delta) was
/// narrower than the scan, so component 1 ran on to delta -> pi. Now the
/// closed-form optimum is checked against the continued stable branch.
#[test]
fn soft_joint_pitch_optimum_agrees_with_the_continued_branch() {
    let s = summary(1e-4, 1.0, 0.0, ModelVariant::FirstPrinciples);
    let comps = nanoswim::branches::helical_components(&simplified(1e-4, ModelVariant::FirstPrinciples)).unwrap();
    assert!(comps.len() >= 2 && comps[0].delta_hi < comps[1].delta_lo, "components {comps:?}");
    let b = s.stable_helical.as_ref().unwrap();
    let best = b.points.iter().filter(|p| p.stable()).max_by(|x, y| x.pitch.abs().total_cmp(&y.pitch.abs())).unwrap();
    let (pm, wz) = (s.pitch_max.unwrap(), s.omega_z.unwrap());
    assert!(pm >= best.pitch.abs() * (1.0 - 1e-9) && pm <= 1.05 * best.pitch.abs(), "pitch_max {pm} vs continued {}", best.pitch.abs());
    assert!(wz / best.omega < 1.5 && best.omega / wz < 1.5, "omega_z {wz} vs continued {}", best.omega);
    assert!(pm > 0.13, "{pm}");
}

/// For a very soft joint the two helical components nearly touch: at
/// `alpha = 1e-5` both run at `omega ≈ 3.7496` with `delta` 2.3e-3 apart, and
/// a step of the engine once landed on component 2 (four unstable
/// eigenvalues) and reported a step-out there. Independently (num-dual
/// Jacobians along component 1, from its junction to `delta = 0.05`) the
/// stable branch never loses stability: `summary` must report no step-out.
#[test]
fn soft_joint_branch_stays_on_its_component() {
    use nanoswim::branches::helical_components;
    for alpha in [1e-5, 3e-6, 1e-6] {
        let sw = simplified(alpha, ModelVariant::FirstPrinciples);
        let c1 = helical_components(&sw).unwrap().into_iter().next().unwrap();
        let mut top_max = f64::NEG_INFINITY;
        for k in 0..=56 {
            let t = 10f64.powf(-7.0 + k as f64 / 8.0);
            let d = c1.delta_hi - (c1.delta_hi - 0.05) * t;
            let (_, j) = dual_jacobian(&sw, d, Twin::Plus);
            let top = sorted_eigs(&j)[0].re;
            top_max = top_max.max(top / j.norm());
        }
        assert!(top_max < 0.0, "alpha {alpha}: component 1 is stable (largest Re lambda / |J| = {top_max:e})");
        if alpha < 3e-6 {
            continue;
        }
        let s = summary(alpha, 1.0, 0.0, ModelVariant::FirstPrinciples);
        assert!(s.step_out.is_none(), "alpha {alpha}: no step-out, got {:?}", s.step_out);
        assert!(s.search_limit >= 1e4, "alpha {alpha}: searched to {}", s.search_limit);
    }
    // softer still, the components nearly touch and a step may still land on
    // component 2: a step-out read from it must never pass as located
    let s = summary(1e-6, 1.0, 0.0, ModelVariant::FirstPrinciples);
    if let Some(so) = &s.step_out {
        assert!(!so.located, "alpha 1e-6: component 1 is stable, yet a located step-out {so:?}");
        assert!(s.notes.iter().any(|n| n.contains("not on the closed-form component")), "alpha 1e-6: the note says why: {:?}", s.notes);
    }
}

/// The stable helical branch continued in `ln omega` to `omega = 1e5`: the
/// first-principles model has no Hopf point on it (the closed-form branch's
/// weak pair stays at `-C/omega^2 < 0`, resolved by the balanced exact
/// Jacobian, [`first_principles_search_reaches_asymptotic_regime`]), but the
/// continued Jacobian's rounding reaches that real part near `omega ~ 1e4`:
/// no Hopf event is reported there, the unresolved sign changes are
/// precision warnings. The printed model's genuine Hopf points on the same
/// kind of run are located against [`independent_hopf`].
#[test]
fn no_hopf_event_at_the_rounding_level_of_the_continued_jacobian() {
    use nanoswim::analysis::{bifurcation_diagram, DiagramSettings};
    use nanoswim::continuation::{BifurcationKind, BranchWarning, ContinuationSettings, ParameterMap, StopReason};
    let run = |sw: &Swimmer, omega_max: f64| {
        let base = DiagramSettings::default();
        let continuation = ContinuationSettings { parameter_map: ParameterMap::Log, max_steps: 1000, ..base.continuation.clone() };
        let s = DiagramSettings { omega_max, search_max: omega_max, continuation, ..base };
        let d = bifurcation_diagram(sw, &s).unwrap();
        d.stable_helical().expect("a stable helical branch").branch.clone()
    };
    for alpha in [0.05, 0.4, 1.0] {
        let b = run(&simplified(alpha, ModelVariant::FirstPrinciples), 1e5);
        assert_eq!(b.stop, StopReason::ParameterBound, "alpha {alpha}");
        let hopf: Vec<f64> = b.bifurcations.iter().filter(|x| x.kind == BifurcationKind::Hopf).map(|x| x.point.omega).collect();
        let precision: Vec<f64> = b.warnings.iter().filter_map(|w| if let BranchWarning::Precision { p_to, .. } = w { Some(*p_to) } else { None }).collect();
        println!("alpha {alpha}: {} points, Hopf events {hopf:?}, precision warnings at omega {precision:?}", b.points.len());
        assert!(hopf.iter().all(|&w| w <= 1e4), "alpha {alpha}: Hopf events past omega 1e4: {hopf:?}");
    }
    // genuine Hopf points of the printed model (alpha 0.4: 36.4657, alpha 2: 169.13)
    for alpha in [0.4, 2.0] {
        let sw = simplified(alpha, ModelVariant::PaperPrinted);
        let (w_ref, im_ref) = independent_hopf(&sw).unwrap();
        let b = run(&sw, 1e3);
        let h = b.bifurcations.iter().filter(|x| x.kind == BifurcationKind::Hopf).min_by(|x, y| (x.point.omega - w_ref).abs().total_cmp(&(y.point.omega - w_ref).abs())).expect("a Hopf event");
        println!("printed alpha {alpha}: Hopf at {} (independent {w_ref}), located {}", h.point.omega, h.raw.located);
        assert!(h.raw.located, "alpha {alpha}");
        assert!((h.point.omega - w_ref).abs() <= 1e-7 * w_ref, "alpha {alpha}: {} vs {w_ref}", h.point.omega);
        assert!((h.hopf.unwrap().omega - im_ref).abs() <= 1e-6 * im_ref, "alpha {alpha}");
    }
}

#[test]
fn unstable_counts_past_omega_1e4_follow_the_weak_pair_or_say_why_not() {
    use nanoswim::analysis::{bifurcation_diagram, DiagramSettings};
    use nanoswim::branches::weak_pair;
    use nanoswim::continuation::{BranchWarning, ContinuationSettings, ParameterMap, StopReason};
    // past omega ~ 1e4 the computed real part of the weak pair (-C/omega^2,
    // closed form) is below the noise of the continued Jacobian: the count
    // flipped to 2 at omega = 13241 (alpha = 1). Every point's count must be
    // the closed form's (C > 0: 0 unstable on the stable helical branch),
    // except where a Precision warning states a noise covering the real part
    for alpha in [1.0, 0.4, 0.05] {
        let sw = simplified(alpha, ModelVariant::FirstPrinciples);
        let wp = weak_pair(&sw).unwrap();
        assert!(wp.c > 0.0);
        let base = DiagramSettings::default();
        let continuation = ContinuationSettings { parameter_map: ParameterMap::Log, max_steps: 1000, ..base.continuation.clone() };
        let s = DiagramSettings { omega_max: 1e5, search_max: 1e5, continuation, ..base };
        let d = bifurcation_diagram(&sw, &s).unwrap();
        let b = &d.stable_helical().expect("a stable helical branch").branch;
        assert_eq!(b.stop, StopReason::ParameterBound, "alpha {alpha}");
        let flags: Vec<(f64, f64, f64)> = b
            .warnings
            .iter()
            .filter_map(|w| if let BranchWarning::Precision { p_from, p_to, floor, .. } = w { Some((p_from.min(*p_to), p_from.max(*p_to), *floor)) } else { None })
            .collect();
        let flag_at = |omega: f64| flags.iter().filter(|f| f.0 <= omega && omega <= f.1).map(|f| f.2).fold(None, |m: Option<f64>, f| Some(m.map_or(f, |m| m.max(f))));
        let (mut flagged, mut noisy, mut past) = (0, 0, 0);
        for pt in b.points.iter().filter(|p| p.omega >= wp.omega_valid.max(1e3)) {
            past += 1;
            let re = wp.re(pt.omega);
            // the engine's own spectrum: its largest real part
            let raw = pt.eigenvalues.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
            match flag_at(pt.omega) {
                Some(floor) => {
                    flagged += 1;
                    // the stated noise covers what the spectrum showed when it is wrong in sign
                    if raw > 0.0 {
                        noisy += 1;
                        assert!(floor >= raw, "alpha {alpha}, omega {}: raw Re {raw:e} above the stated noise {floor:e}", pt.omega);
                    }
                }
                None => assert!(raw < 0.0 && pt.n_unstable == 0, "alpha {alpha}, omega {}: count {} (closed form 0, Re {re:e}, computed {raw:e}) and no Precision warning", pt.omega, pt.n_unstable),
            }
            assert_eq!(pt.n_unstable, 0, "alpha {alpha}, omega {}: the count flipped (Re {re:e}, computed {raw:e})", pt.omega);
        }
        println!("alpha {alpha}: {past} points past omega {:.0}, {flagged} flagged, {noisy} with a computed Re > 0", wp.omega_valid.max(1e3));
        assert!(past >= 10, "alpha {alpha}: {past} points");
    }
}

