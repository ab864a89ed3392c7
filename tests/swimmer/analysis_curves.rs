//! The swimmer's two-parameter curves against the closed forms and the
//! one-parameter engine.

use nanoswim::analysis::{bifurcation_diagram, generalized_hopf_points, omega0_curve, step_out_curve, DiagramSettings, StepOut, SwimmerCurveSettings};
use nanoswim::branches::{omega_0, tumbling_omega};
use nanoswim::model::{ModelVariant, Params, Swimmer};

fn swimmer(alpha: f64, variant: ModelVariant) -> Swimmer {
    Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), variant).unwrap()
}

#[test]
fn omega0_alpha_matches_the_closed_form_over_six_decades() {
    let sw = swimmer(1.0, ModelVariant::FirstPrinciples);
    let mut s = SwimmerCurveSettings::new(1e-3, 1e3);
    s.at = vec![1e-3, 0.01, 0.37, 1.0, 42.0, 1e3];
    let curve = omega0_curve(&sw, &s).unwrap();
    assert!(curve.search_limit.is_none(), "{:?}", curve.search_limit);
    assert_eq!(curve.at.len(), s.at.len());
    let mut compared = 0;
    for (i, p) in curve.at.iter().chain(curve.points.iter().step_by(7)).enumerate() {
        let a = p.value;
        if i < s.at.len() {
            assert!((a - s.at[i]).abs() <= 1e-12 * s.at[i]);
        }
        let sa = swimmer(a, ModelVariant::FirstPrinciples);
        // on planar tumbling: omega = alpha delta / r_dz(delta) (closed form)
        let wt = tumbling_omega(&sa, p.delta).unwrap();
        assert!((p.omega - wt).abs() <= 1e-9 * wt, "alpha {a}: {} vs tumbling closed form {wt}", p.omega);
        // at the junction with the helical branch (closed form, where its scan finds it):
        // omega_0 = alpha delta / r_dz(delta) at the junction's delta (the helical
        // closed form is 0/0-like at the junction and loses digits there)
        if let Ok(j) = omega_0(&sa) {
            compared += 1;
            assert!((p.delta - j.delta).abs() <= 1e-9 * j.delta, "alpha {a}: delta {} vs {}", p.delta, j.delta);
            assert!((p.omega - j.omega_tumbling).abs() <= 1e-9 * j.omega_tumbling, "alpha {a}: {} vs closed form {}", p.omega, j.omega_tumbling);
            assert!((p.omega - j.omega).abs() <= 1e-7 * j.omega, "alpha {a}: {} vs helical closed form {}", p.omega, j.omega);
        }
    }
    assert_eq!(curve.at.len(), s.at.len());
    assert!(compared >= 10, "only {compared} points compared with the junction");
    // the range is covered to both ends (the end points are the requested ones)
    let first = curve.points.iter().chain(curve.at.iter()).map(|p| p.value).fold(f64::INFINITY, f64::min);
    let last = curve.points.iter().chain(curve.at.iter()).map(|p| p.value).fold(0.0, f64::max);
    assert!(first <= 1e-3 * (1.0 + 1e-9) && last >= 1e3 * (1.0 - 1e-9), "{first} {last}");
}

#[test]
fn printed_model_step_out_hopf_curve_and_generalized_hopf_points() {
    let sw = swimmer(0.4, ModelVariant::PaperPrinted);
    let mut s = SwimmerCurveSettings::new(0.03, 1.5);
    s.at = vec![0.05, 0.4, 1.0];
    let curve = step_out_curve(&sw, 0.4, &s).unwrap();
    assert!(curve.points.iter().all(|p| p.kind == "hopf"));
    // each requested point agrees with the one-parameter engine's step-out there
    for p in &curve.at {
        let d = bifurcation_diagram(&swimmer(p.value, ModelVariant::PaperPrinted), &DiagramSettings::default()).unwrap();
        match d.step_out {
            StepOut::Hopf { omega, l1, .. } => {
                assert!((p.omega - omega).abs() <= 1e-7 * omega, "alpha {}: {} vs one-parameter {}", p.value, p.omega, omega);
                // l1's magnitude depends on the chart (the eigenvector normalisation), its sign does not
                let (a, b) = (p.l1.unwrap(), l1.unwrap());
                assert!(a * b > 0.0, "l1 {a} vs {b}");
            }
            other => panic!("alpha {}: step-out {other:?}", p.value),
        }
    }
    // l1 < 0 at alpha = 0.4, > 0 at 0.05 and at 1: two generalised Hopf points between
    let l1_at = |a: f64| curve.at.iter().find(|p| (p.value - a).abs() < 1e-9 * a).unwrap().l1.unwrap();
    assert!(l1_at(0.4) < 0.0 && l1_at(0.05) > 0.0 && l1_at(1.0) > 0.0);
    let gh = generalized_hopf_points(&curve);
    assert_eq!(gh.len(), 2, "{gh:?}");
    assert!(gh.iter().any(|g| g.value > 0.05 && g.value < 0.4) && gh.iter().any(|g| g.value > 0.4 && g.value < 1.0));
    // the sign of l1 changes exactly across each located point
    for g in &gh {
        let below = curve.points.iter().filter(|p| p.value < g.value * (1.0 - 1e-3)).max_by(|a, b| a.value.total_cmp(&b.value)).unwrap();
        let above = curve.points.iter().filter(|p| p.value > g.value * (1.0 + 1e-3)).min_by(|a, b| a.value.total_cmp(&b.value)).unwrap();
        assert!(below.l1.unwrap() * above.l1.unwrap() < 0.0);
    }
}

#[test]
fn bad_ranges_are_typed_errors() {
    let sw = swimmer(1.0, ModelVariant::FirstPrinciples);
    assert!(omega0_curve(&sw, &SwimmerCurveSettings::new(2.0, 1.0)).is_err());
    assert!(omega0_curve(&sw, &SwimmerCurveSettings::new(-1.0, 1.0)).is_err());
    let mut s = SwimmerCurveSettings::new(0.5, 1.5);
    s.at = vec![3.0];
    assert!(omega0_curve(&sw, &s).is_err());
}


use crate::common::cli;

#[test]
fn cli_curve_bad_ranges_and_json() {
    for args in [
        ["curve", "omega0", "--param", "alpha", "--from", "2", "--to", "1", "--json"],
        ["curve", "omega0", "--param", "alpha", "--from", "-1", "--to", "1", "--json"],
        ["curve", "omega0", "--param", "alpha", "--from", "1", "--to", "1", "--json"],
    ] {
        let (code, out, err) = cli::run(&args);
        assert_ne!(code, 0, "{args:?}");
        assert!(out.is_empty());
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    let (code, out, _) = cli::run(&["curve", "omega0", "--param", "alpha", "--from", "0.5", "--to", "1.5", "--at", "1", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["kind"], "omega0");
    let at = &v["at"][0];
    assert_eq!(at["type"], "pitchfork");
    // omega_0 at alpha = 1 from the closed form
    let j = omega_0(&swimmer(1.0, ModelVariant::FirstPrinciples)).unwrap();
    let w = at["omega"].as_f64().unwrap();
    assert!((w - j.omega_tumbling).abs() <= 1e-9 * j.omega_tumbling, "{w} vs {}", j.omega_tumbling);
}

fn slender(alpha: f64, eta: f64, h: f64, variant: ModelVariant) -> Swimmer {
    Swimmer::new(Params::slender(alpha, 1.0, eta, h).unwrap(), variant).unwrap()
}

#[test]
fn omega0_eta_matches_the_closed_form() {
    use nanoswim::analysis::CurveParam;
    let sw = slender(1.0, 1.0, 0.0, ModelVariant::FirstPrinciples);
    let mut s = SwimmerCurveSettings::for_param(CurveParam::Eta, 0.05, 20.0);
    s.at = vec![0.05, 0.3, 1.0, 2.5, 20.0];
    let curve = omega0_curve(&sw, &s).unwrap();
    assert!(curve.search_limit.is_none(), "{:?}", curve.search_limit);
    assert_eq!(curve.at.len(), s.at.len(), "{:?}", curve.at);
    let mut compared = 0;
    for p in curve.at.iter().chain(curve.points.iter().step_by(5)) {
        let se = slender(1.0, p.value, 0.0, ModelVariant::FirstPrinciples);
        let wt = tumbling_omega(&se, p.delta).unwrap();
        assert!((p.omega - wt).abs() <= 1e-9 * wt, "eta {}: {} vs tumbling closed form {wt}", p.value, p.omega);
        if let Ok(j) = omega_0(&se) {
            compared += 1;
            assert!((p.delta - j.delta).abs() <= 1e-9 * j.delta, "eta {}: delta {} vs {}", p.value, p.delta, j.delta);
            assert!((p.omega - j.omega_tumbling).abs() <= 1e-9 * j.omega_tumbling, "eta {}: {} vs closed form {}", p.value, p.omega, j.omega_tumbling);
        }
    }
    assert!(compared >= 8, "only {compared} points compared with the junction");
}

#[test]
fn printed_model_step_out_over_eta_matches_the_one_parameter_engine() {
    use nanoswim::analysis::CurveParam;
    let sw = slender(0.4, 1.0, 0.0, ModelVariant::PaperPrinted);
    let mut s = SwimmerCurveSettings::for_param(CurveParam::Eta, 0.5, 2.0);
    s.at = vec![0.5, 0.8, 1.0, 1.6, 2.0];
    let curve = step_out_curve(&sw, 1.0, &s).unwrap();
    eprintln!("eta step-out: {} points, at {:?}, special {:?}, limit {:?}", curve.points.len(), curve.at.iter().map(|p| (p.value, p.omega, p.l1)).collect::<Vec<_>>(), curve.special, curve.search_limit);
    assert!(curve.points.iter().all(|p| p.kind == "hopf"));
    assert_eq!(curve.at.len(), s.at.len());
    for p in &curve.at {
        let d = bifurcation_diagram(&slender(0.4, p.value, 0.0, ModelVariant::PaperPrinted), &DiagramSettings::default()).unwrap();
        match d.step_out {
            StepOut::Hopf { omega, .. } => assert!((p.omega - omega).abs() <= 1e-7 * omega, "eta {}: {} vs one-parameter {}", p.value, p.omega, omega),
            other => panic!("eta {}: step-out {other:?}", p.value),
        }
    }
}

/// The folds of the `+` conic family (what replaces omega_0 for h > 0) as
/// one curve in (h, omega): each requested point against the folds the
/// one-parameter conic diagram locates at that h, and the cusp where the two
/// folds meet against the diagrams just below (two folds) and above (none).
#[test]
fn conic_folds_over_h_match_the_one_parameter_conic_diagram() {
    use nanoswim::analysis::{conic_diagram, conic_fold_curves, ConicSettings, CurveParam};
    use nanoswim::continuation::BifurcationKind;
    let alpha = 0.3991;
    let conic = ConicSettings::default();
    let folds_at = |h: f64| -> Vec<f64> {
        let d = conic_diagram(&slender(alpha, 1.0, h, ModelVariant::FirstPrinciples), &conic).unwrap();
        d.families.iter().flat_map(|f| f.branch.bifurcations.iter()).filter(|b| b.kind == BifurcationKind::Fold).map(|b| b.point.omega).collect()
    };
    let mut s = SwimmerCurveSettings::for_param(CurveParam::H, 0.01, 0.3);
    s.at = vec![0.05, 0.1];
    let curves = conic_fold_curves(&slender(alpha, 1.0, 0.01, ModelVariant::FirstPrinciples), &conic, &s).unwrap();
    // both folds at h = 0.01 lie on one curve
    assert_eq!(curves.len(), 1, "{curves:?}");
    let c = &curves[0];
    assert!(c.points.iter().all(|p| p.kind == "fold"));
    for h in [0.05, 0.1] {
        let folds = folds_at(h);
        let ours: Vec<f64> = c.at.iter().filter(|p| (p.value - h).abs() <= 1e-12).map(|p| p.omega).collect();
        assert_eq!(ours.len(), 2, "h {h}: {ours:?}");
        assert_eq!(folds.len(), 2, "h {h}: {folds:?}");
        for w in ours {
            let near = folds.iter().copied().min_by(|a, b| (a - w).abs().total_cmp(&(b - w).abs())).unwrap();
            assert!((w - near).abs() <= 1e-7 * near, "h {h}: fold curve {w} vs one-parameter {near}");
        }
    }
    let cusps: Vec<_> = c.special.iter().filter(|p| p.kind == "cusp").collect();
    assert_eq!(cusps.len(), 1, "{:?}", c.special);
    let hc = cusps[0].value;
    assert_eq!(folds_at(hc * 0.97).len(), 2);
    assert_eq!(folds_at(hc * 1.03).len(), 0);
    // the two folds close in on the cusp frequency from both sides
    let f = folds_at(hc * 0.995);
    assert!(f.iter().all(|w| (w - cusps[0].omega).abs() <= 0.02 * cusps[0].omega), "{f:?} vs cusp {}", cusps[0].omega);
}

#[test]
fn physical_step_out_over_k_in_hz_matches_one_parameter_runs() {
    use nanoswim::analysis::{physical_step_out_curve, PhysicalParam};
    use nanoswim::model::PhysicalParams;
    let pp = PhysicalParams::paper_nominal();
    let ks = [2e-17, 3.25e-17, 6e-17];
    let c = physical_step_out_curve(&pp, ModelVariant::FirstPrinciples, PhysicalParam::K, 1.5e-17, 8e-17, &ks).unwrap();
    eprintln!("k curve: {} points, at {:?}, limit {:?}", c.curve.points.len(), c.curve.at.iter().zip(&c.at_f_hz).map(|(p, f)| (p.value, p.omega, *f, p.kind)).collect::<Vec<_>>(), c.curve.search_limit);
    assert_eq!(c.curve.at.len(), ks.len());
    for ((p, f), k) in c.curve.at.iter().zip(&c.at_f_hz).zip(ks) {
        assert!((p.value - k).abs() <= 1e-9 * k);
        let q = PhysicalParam::K.set(&pp, k);
        let sw = Swimmer::first_principles(q.to_params(1.0).unwrap()).unwrap();
        let d = bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap();
        let (kind, w) = match d.step_out {
            StepOut::Fold { omega, .. } => ("fold", omega),
            StepOut::Hopf { omega, .. } => ("hopf", omega),
            other => panic!("k {k}: {other:?}"),
        };
        assert_eq!(p.kind, kind);
        let fz = q.units().unwrap().hz(w);
        assert!((f - fz).abs() <= 1e-7 * fz, "k {k}: {f} Hz vs one-parameter {fz} Hz");
    }
}

/// The JSON object a successful `nanoswim` run prints.
fn curve_json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = cli::run(args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn cli_curve_eta_json() {
    let v = curve_json(&["curve", "omega0", "--param", "eta", "--from", "0.5", "--to", "2", "--at", "1.5", "--json"]);
    assert_eq!(v["param"], "eta");
    let at = &v["at"][0];
    let j = omega_0(&slender(1.0, 1.5, 0.0, ModelVariant::FirstPrinciples)).unwrap();
    let w = at["omega"].as_f64().unwrap();
    assert!((w - j.omega_tumbling).abs() <= 1e-9 * j.omega_tumbling, "{w} vs {}", j.omega_tumbling);
    let (code, _, err) = cli::run(&["curve", "omega0", "--param", "eta", "--from", "0", "--to", "2", "--json"]);
    assert_ne!(code, 0);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// The drag homotopy between the simplified and the spheroid drag with the
/// printed a_3: the Hopf step-out of s = 0 turns back in s (two Hopf points
/// meet), the fold of s = 1 comes in from high frequency; each checked
/// against one-parameter diagrams at fixed s.
#[test]
fn drag_homotopy_hopf_turns_back_and_the_fold_takes_over() {
    use nanoswim::analysis::{drag_homotopy, CurveParam};
    use nanoswim::continuation::BifurcationKind;
    use nanoswim::model::PhysicalParams;
    let pp = PhysicalParams::paper_nominal();
    let spheroid = pp.to_params(1.0).unwrap().drag;
    let sw = Swimmer::new(Params::slender(pp.alpha(), 1.0, 1.0, 0.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let at = [0.0, 0.02, 0.5, 1.0];
    let h = drag_homotopy(&sw, &spheroid, &at, 500.0).unwrap();
    eprintln!("turn {:?}; hopf limit {:?}; fold limit {:?}; specials {:?} {:?}", h.hopf_turn, h.hopf.search_limit, h.fold.search_limit, h.hopf.special, h.fold.special);
    let param = CurveParam::Drag(spheroid);
    let diagram = |s: f64| bifurcation_diagram(&param.swimmer_at(&sw, s).unwrap(), &DiagramSettings::default()).unwrap();
    // requested points against the one-parameter step-out at that s
    for p in h.hopf.at.iter().filter(|p| p.value == 0.0 || p.omega < 45.0) {
        match diagram(p.value).step_out {
            StepOut::Hopf { omega, .. } => assert!((p.omega - omega).abs() <= 1e-7 * omega, "s {}: {} vs {omega}", p.value, p.omega),
            other => panic!("s {}: {other:?}", p.value),
        }
    }
    for p in h.fold.at.iter().filter(|p| p.value >= 0.5) {
        match diagram(p.value).step_out {
            StepOut::Fold { omega, .. } => assert!((p.omega - omega).abs() <= 1e-7 * omega, "s {}: {} vs {omega}", p.value, p.omega),
            other => panic!("s {}: {other:?}", p.value),
        }
    }
    // s = 1 is the nominal spheroid swimmer: its fold at 14.71 Hz
    let f1 = h.fold.at.iter().find(|p| p.value == 1.0).unwrap();
    let hz = pp.units().unwrap().hz(f1.omega);
    assert!((hz - 14.71).abs() <= 5e-3, "{hz}");
    // the Hopf curve turns back in s; just below the turn the stable branch
    // has two Hopf points and steps out by a Hopf, just above none and a fold
    let turn = h.hopf_turn.expect("the Hopf curve turns back in s");
    assert!(turn.s > 0.0 && turn.s < 1.0);
    let below = diagram(turn.s * 0.98);
    let above = diagram(turn.s * 1.02);
    // Hopf points that bound the stable part of the branch (no unstable eigenvalue on one side)
    let bounding = |d: &nanoswim::analysis::Diagram| -> Vec<f64> {
        let b = &d.stable_helical().unwrap().branch.bifurcations;
        b.iter().filter(|b| b.kind == BifurcationKind::Hopf && (b.unstable_before == Some(0) || b.unstable_after == Some(0))).map(|b| b.point.omega).collect()
    };
    let hopfs = |d: &nanoswim::analysis::Diagram| bounding(d).len();
    assert!(matches!(below.step_out, StepOut::Hopf { .. }), "{:?}", below.step_out);
    assert!(matches!(above.step_out, StepOut::Fold { .. }), "{:?}", above.step_out);
    assert!(hopfs(&below) >= 2, "{}", hopfs(&below));
    assert_eq!(hopfs(&above), 0);
    // the two Hopf points of the branch just below the turn close in on the turn's frequency
    let w = bounding(&below);
    assert!(w.iter().take(2).all(|x| (x - turn.omega).abs() <= 0.15 * turn.omega), "{w:?} vs {}", turn.omega);
    // both curves continue to high frequency as s -> 0: neither ends at a codimension-two point in the range
    assert!(h.hopf.special.iter().all(|p| p.kind != "bogdanov-takens" && p.kind != "fold-hopf"), "{:?}", h.hopf.special);
    assert!(h.fold.special.is_empty(), "{:?}", h.fold.special);
    assert!(h.fold.points.iter().all(|p| p.kind == "fold"));
    let top = h.fold.points.iter().max_by(|a, b| a.omega.total_cmp(&b.omega)).unwrap();
    assert!(top.omega >= 500.0 && top.value < 0.01, "{top:?}");
}

/// Which coefficient removes the Hopf: blending only the axial rotational
/// drag d_t (0 -> spheroid) turns the Hopf curve back at the same s as the
/// whole homotopy and gives the fold at s = 1 within 0.1 % of the spheroid
/// swimmer's; blending only c_n (2 -> 1.51) keeps the Hopf curve to s = 1.
#[test]
fn drag_homotopy_the_axial_rotational_drag_removes_the_hopf() {
    use nanoswim::analysis::drag_homotopy;
    use nanoswim::model::{DragCoefficients, PhysicalParams};
    let pp = PhysicalParams::paper_nominal();
    let sph = pp.to_params(1.0).unwrap().drag;
    let sw = Swimmer::new(Params::slender(pp.alpha(), 1.0, 1.0, 0.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let base = DragCoefficients::slender(1.0);
    let mut only_dt = base;
    only_dt.head.d_t = sph.head.d_t;
    only_dt.tail.d_t = sph.tail.d_t;
    let mut only_cn = base;
    only_cn.head.c_n = sph.head.c_n;
    only_cn.tail.c_n = sph.tail.c_n;
    let full = drag_homotopy(&sw, &sph, &[1.0], 500.0).unwrap();
    let dt = drag_homotopy(&sw, &only_dt, &[1.0], 500.0).unwrap();
    let cn = drag_homotopy(&sw, &only_cn, &[1.0], 500.0).unwrap();
    let (tf, td) = (full.hopf_turn.unwrap(), dt.hopf_turn.unwrap());
    assert!((tf.s - td.s).abs() <= 1e-3 * tf.s, "{tf:?} vs {td:?}");
    let (w1, wd) = (full.fold.at[0].omega, dt.fold.at[0].omega);
    assert!((w1 - wd).abs() <= 1e-3 * w1, "{w1} vs {wd}");
    assert!(cn.hopf_turn.is_none(), "{:?}", cn.hopf_turn);
    assert!(cn.hopf.search_limit.is_none() && cn.hopf.at.iter().any(|p| (p.value - 1.0).abs() <= 1e-12), "the Hopf curve reaches s = 1 with c_n alone: {:?}", cn.hopf.search_limit);
}

/// Every line of `expected` must appear in docs/codim2.md (the numbers it
/// quotes are recomputed here: a change that moves one fails this test and
/// prints the block to paste).
fn quotes_codim2(expected: &str) {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/codim2.md");
    let text = std::fs::read_to_string(&p).unwrap();
    let missing: Vec<&str> = expected.lines().filter(|l| !l.trim().is_empty() && !text.contains(l.trim())).collect();
    assert!(missing.is_empty(), "docs/codim2.md does not quote what the code computes now.\nmissing:\n{}\n\nexpected block:\n{expected}", missing.join("\n"));
}

#[test]
fn docs_codim2_numbers() {
    use nanoswim::analysis::{conic_fold_curves, drag_homotopy, physical_step_out_curve, ConicSettings, CurveParam, PhysicalParam};
    use nanoswim::model::PhysicalParams;
    let mut lines = String::new();
    // eta: the printed model's step-out at alpha = 0.4
    let mut s = SwimmerCurveSettings::for_param(CurveParam::Eta, 0.5, 2.0);
    s.at = vec![1.0];
    let c = step_out_curve(&slender(0.4, 1.0, 0.0, ModelVariant::PaperPrinted), 1.0, &s).unwrap();
    for g in generalized_hopf_points(&c) {
        lines.push_str(&format!("* generalised Hopf point at eta = {:.4}, omega = {:.2}\n", g.value, g.omega));
    }
    // h: the folds of the conic family
    let mut s = SwimmerCurveSettings::for_param(CurveParam::H, 0.01, 0.3);
    s.at = vec![0.05];
    let cs = conic_fold_curves(&slender(0.3991, 1.0, 0.01, ModelVariant::FirstPrinciples), &ConicSettings::default(), &s).unwrap();
    for p in cs[0].at.iter() {
        lines.push_str(&format!("* h = {:.2}: fold at omega = {:.4}\n", p.value, p.omega));
    }
    for p in &cs[0].special {
        lines.push_str(&format!("* {} at h = {:.4}, omega = {:.4}\n", p.kind, p.value, p.omega));
    }
    // physical: the step-out over k in Hz
    let pp = PhysicalParams::paper_nominal();
    let ks = [2e-17, 3.25e-17, 6e-17];
    let c = physical_step_out_curve(&pp, ModelVariant::FirstPrinciples, PhysicalParam::K, 1.5e-17, 8e-17, &ks).unwrap();
    for (p, f) in c.curve.at.iter().zip(&c.at_f_hz) {
        lines.push_str(&format!("| {:.3e} | {:.4} | {:.3} | {} |\n", p.value, p.omega, f, p.kind));
    }
    // physical: the step-out over eta (spheroid tail) in Hz
    let c = physical_step_out_curve(&pp, ModelVariant::FirstPrinciples, PhysicalParam::Eta, 0.4, 3.0, &[0.5, 1.0, 1.6, 2.5]).unwrap();
    assert!(c.curve.search_limit.is_none() && c.curve.points.iter().all(|p| p.kind == "fold"), "{:?}", c.curve.search_limit);
    for (p, f) in c.curve.at.iter().zip(&c.at_f_hz) {
        lines.push_str(&format!("| {:.2} | {:.4} | {:.3} | {} |\n", p.value, p.omega, f, p.kind));
    }
    // the drag homotopy
    let sph = pp.to_params(1.0).unwrap().drag;
    let sw = Swimmer::new(Params::slender(pp.alpha(), 1.0, 1.0, 0.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let h = drag_homotopy(&sw, &sph, &[0.0, 1.0], 500.0).unwrap();
    let u = pp.units().unwrap();
    let t = h.hopf_turn.unwrap();
    let h0 = h.hopf.at.iter().find(|p| p.value == 0.0).unwrap();
    let f1 = h.fold.at.iter().find(|p| p.value == 1.0).unwrap();
    lines.push_str(&format!("* s = 0: Hopf at omega = {:.3} ({:.2} Hz)\n", h0.omega, u.hz(h0.omega)));
    lines.push_str(&format!("* s = 1: fold at omega = {:.3} ({:.2} Hz)\n", f1.omega, u.hz(f1.omega)));
    lines.push_str(&format!("* the Hopf curve turns back at s = {:.6}, omega = {:.4} ({:.3} Hz), where d_t = {:.3e}\n", t.s, t.omega, u.hz(t.omega), t.s * sph.tail.d_t));
    // the a_3 homotopy of the printed model's Hopf step-out (alpha = 0.4)
    let c = nanoswim::analysis::a3_homotopy(&swimmer(0.4, ModelVariant::PaperPrinted), &[0.25, 0.5, 0.75, 1.0], 500.0).unwrap();
    for p in c.at.iter().rev() {
        lines.push_str(&format!("| {:.2} | {:.3} | {:.3e} |\n", p.value, p.omega, p.l1.unwrap()));
    }
    eprintln!("{lines}");
    quotes_codim2(&lines);
}

#[test]
fn cli_curve_physical_and_drag_json() {
    use nanoswim::model::PhysicalParams;
    let (code, out, err) = cli::run(&["curve", "step-out", "--param", "k", "--from", "1.5e-17", "--to", "8e-17", "--at", "3.25e-17", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let at = &v["at"][0];
    assert_eq!(at["type"], "fold");
    let (w, f) = (at["omega"].as_f64().unwrap(), at["f_hz"].as_f64().unwrap());
    let u = PhysicalParams::paper_nominal().units().unwrap();
    assert!((f - u.hz(w)).abs() <= 1e-12 * f);
    // the nominal swimmer's fold (docs/paper-comparison.md: 14.71 Hz)
    assert!((f - 14.71).abs() <= 5e-3, "{f}");
    let (code, out, err) = cli::run(&["curve", "step-out", "--param", "drag", "--from", "0", "--to", "1", "--at", "0,1", "--model", "paper-printed", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["curves"], 2);
    let kinds: Vec<&str> = v["at"].as_array().unwrap().iter().map(|p| p["type"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["hopf", "fold"]);
    // `turns`: the Hopf curve's located turn in s, as drag_homotopy returns it
    let nominal = PhysicalParams::paper_nominal();
    let sw = Swimmer::new(Params::slender(nominal.alpha(), 1.0, 1.0, 0.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let api = nanoswim::analysis::drag_homotopy(&sw, &nominal.to_params(1.0).unwrap().drag, &[0.0, 1.0], 500.0).unwrap();
    let turn = api.hopf_turn.expect("the Hopf curve turns in s");
    let turns = v["turns"].as_array().unwrap();
    let t = turns.iter().find(|t| t["curve"] == 0 && (t["value"].as_f64().unwrap() - turn.s).abs() <= 1e-9 * turn.s).unwrap_or_else(|| panic!("{turns:?} vs {turn:?}"));
    assert!((t["omega"].as_f64().unwrap() - turn.omega).abs() <= 1e-9 * turn.omega, "{t} vs {turn:?}");
    assert!(t["delta"].as_f64().unwrap().is_finite());
    // a turn is where s is largest: no point of the Hopf curve lies beyond it
    let s_max = v["points"].as_array().unwrap().iter().filter(|p| p["type"] == "hopf").map(|p| p["value"].as_f64().unwrap()).fold(0.0, f64::max);
    assert!(s_max <= turn.s * (1.0 + 1e-9), "{s_max} beyond the turn {}", turn.s);
    for args in [["curve", "step-out", "--param", "drag", "--from", "0", "--to", "2", "--json"], ["curve", "omega0", "--param", "k", "--from", "1e-17", "--to", "2e-17", "--json"]] {
        let (code, _, err) = cli::run(&args);
        assert_ne!(code, 0);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

/// The closed-form Jacobian of the swimmer's augmented systems (the
/// printed model's Hopf system in (ln omega, ln alpha), the fold system in
/// (ln omega, ln eta), the symmetric branch-point system of omega_0) against
/// the nested dual-number sweeps through their residuals.
#[test]
fn swimmer_augmented_jacobian_closed_form_matches_nested_duals() {
    use nanoswim::analysis::{CurveParam, SwimmerProblem2};
    use nanoswim::continuation::codim2::{CurveKind, CurveSystem};
    use nanoswim::continuation::derivatives::linearize_sweeps;
    use nanoswim::continuation::{BifurcationKind, Problem};
    let sw = swimmer(0.4, ModelVariant::PaperPrinted);
    let d = bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap();
    let bif = d.stable_helical().unwrap().branch.bifurcations.iter().find(|b| b.kind == BifurcationKind::Hopf).unwrap().clone();
    let w = bif.hopf.unwrap().omega;
    let x = bif.raw.x;
    let check = |sys: &CurveSystem<'_, SwimmerProblem2>, z: Vec<f64>, p2: f64| {
        let z0 = nalgebra::DVector::from_vec(z);
        assert!(sys.init_borders(z0.as_slice(), p2));
        // off the curve: perturb every unknown
        let z = z0.map_with_location(|i, _, v| v + 1e-3 * (1.0 + i as f64));
        let exact = sys.linearize(&z, p2 + 1e-3);
        let nested = linearize_sweeps(sys, &z, p2 + 1e-3);
        let scale = nested.fx.amax().max(nested.fp.amax());
        let err = (&exact.f - &nested.f).amax().max((&exact.fx - &nested.fx).amax()).max((&exact.fp - &nested.fp).amax());
        assert!(err <= 1e-10 * scale, "{:?}: {err:e} vs scale {scale}", sys.kind());
    };
    let alpha = SwimmerProblem2::new(&sw, bif.chart).unwrap();
    let hopf = CurveSystem::new(&alpha, CurveKind::Hopf).unwrap();
    check(&hopf, vec![x[0], x[1], x[2], x[3], w, bif.raw.p.ln()], 0.4f64.ln());
    let eta = SwimmerProblem2::with_param(&sw, CurveParam::Eta, bif.chart).unwrap();
    let fold = CurveSystem::new(&eta, CurveKind::Fold).unwrap();
    check(&fold, vec![x[0], x[1], x[2], x[3], bif.raw.p.ln()], 0.0);
    let bp = CurveSystem::symmetric(&alpha, vec![2, 3], vec![0, 1]).unwrap();
    check(&bp, vec![x[2], x[3], bif.raw.p.ln()], 0.4f64.ln());
}

/// The physical swimmer's step-out (spheroid drag, a fold at the nominal
/// parameters) continued over the tail length ratio eta in Hz: each
/// requested point against the one-parameter diagram of the swimmer with
/// that tail (`l_2 = eta l_1`, spheroid drag from `PhysicalParams`) to 1e-7.
#[test]
fn physical_step_out_over_eta_with_spheroid_drag_matches_one_parameter_runs() {
    use nanoswim::analysis::{physical_step_out_curve, PhysicalParam};
    use nanoswim::model::PhysicalParams;
    let pp = PhysicalParams::paper_nominal();
    let eta0 = pp.l2 / pp.l1;
    let etas = [0.5, eta0, 1.6, 2.5];
    let c = physical_step_out_curve(&pp, ModelVariant::PaperPrinted, PhysicalParam::Eta, 0.4, 3.0, &etas).unwrap();
    eprintln!("eta curve: {} points, at {:?}, special {:?}, limit {:?}", c.curve.points.len(), c.curve.at.iter().zip(&c.at_f_hz).map(|(p, f)| (p.value, p.omega, *f, p.kind)).collect::<Vec<_>>(), c.curve.special, c.curve.search_limit);
    assert_eq!(c.curve.at.len(), etas.len());
    for ((p, f), e) in c.curve.at.iter().zip(&c.at_f_hz).zip(etas) {
        assert!((p.value - e).abs() <= 1e-9 * e);
        let q = PhysicalParam::Eta.set(&pp, e);
        let sw = Swimmer::new(q.to_params(1.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
        let d = bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap();
        let (kind, w) = match d.step_out {
            StepOut::Fold { omega, .. } => ("fold", omega),
            StepOut::Hopf { omega, .. } => ("hopf", omega),
            other => panic!("eta {e}: {other:?}"),
        };
        assert_eq!(p.kind, kind, "eta {e}");
        let fz = q.units().unwrap().hz(w);
        assert!((f - fz).abs() <= 1e-7 * fz, "eta {e}: {f} Hz vs one-parameter {fz} Hz");
    }
    // the nominal swimmer steps out by a fold at 14.71 Hz
    let nominal = &c.at_f_hz[1];
    assert!((nominal - 14.71).abs() < 0.005, "{nominal}");
}

/// The spheroid drag in dual numbers: its derivative in the length against
/// a central difference of the f64 formula (step 1e-5 relative, error
/// O(h^2) ~ 1e-10), for a slender (e > 0.5) and a nearly spherical link
/// (e < 0.5, the series branch).
#[test]
fn spheroid_drag_of_a_dual_length_matches_differences_of_the_formula() {
    use nanoswim::model::physical::{spheroid_drag, spheroid_drag_of};
    use num_dual::Dual64;
    for (l, r) in [(2e-6, 1e-7), (2e-6, 0.95e-6)] {
        let d = spheroid_drag_of(1e-3, Dual64::new(l, 1.0), r);
        let h = 1e-5 * l;
        let (p, m) = (spheroid_drag(1e-3, l + h, r), spheroid_drag(1e-3, l - h, r));
        for (dual, fd) in [(d.c_t, (p.c_t - m.c_t) / (2.0 * h)), (d.c_n, (p.c_n - m.c_n) / (2.0 * h)), (d.d_t, (p.d_t - m.d_t) / (2.0 * h)), (d.d_n, (p.d_n - m.d_n) / (2.0 * h))] {
            assert!((dual.eps - fd).abs() <= 1e-7 * fd.abs(), "l {l} r {r}: {} vs {fd}", dual.eps);
        }
        let s = spheroid_drag(1e-3, l, r);
        for (a, b) in [(d.c_t.re, s.c_t), (d.c_n.re, s.c_n), (d.d_t.re, s.d_t), (d.d_n.re, s.d_n)] {
            assert!((a - b).abs() <= 1e-14 * b.abs(), "{a} vs {b}");
        }
    }
}

/// `curve step-out --param eta --physical`: the physical swimmer's fold over
/// the tail length; the point at eta = 1.5 against the one-parameter
/// diagram of that swimmer, and `--physical` with another parameter refused.
#[test]
fn cli_curve_physical_eta_json() {
    use nanoswim::analysis::PhysicalParam;
    use nanoswim::model::PhysicalParams;
    let (code, out, err) = cli::run(&["curve", "step-out", "--param", "eta", "--physical", "--from", "0.5", "--to", "2", "--at", "1.5", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let at = &v["at"][0];
    assert_eq!(at["type"], "fold");
    let q = PhysicalParam::Eta.set(&PhysicalParams::paper_nominal(), 1.5);
    let d = bifurcation_diagram(&Swimmer::first_principles(q.to_params(1.0).unwrap()).unwrap(), &DiagramSettings::default()).unwrap();
    let StepOut::Fold { omega, .. } = d.step_out else { panic!("{:?}", d.step_out) };
    let fz = q.units().unwrap().hz(omega);
    let f = at["f_hz"].as_f64().unwrap();
    assert!((f - fz).abs() <= 1e-7 * fz, "{f} Hz vs one-parameter {fz} Hz");
    let (code, _, err) = cli::run(&["curve", "step-out", "--param", "alpha", "--physical", "--from", "0.5", "--to", "2", "--json"]);
    assert_ne!(code, 0);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// The printed model's Hopf step-out (paper's simplified swimmer, alpha =
/// 0.4) continued through the a_3 homotopy towards first principles: at
/// t = 1 it is the printed model's one-parameter step-out; at t = 0.75,
/// 0.5, 0.25 the one-parameter engine (continuation in ln omega at fixed t
/// with Hopf detection, each run started at the previous t's Hopf state)
/// locates the same Hopf points to 1e-7; l1 < 0 all along (no generalised
/// Hopf point, no codimension-two point at all), and the Hopf point leaves
/// to omega = infinity as t -> 0 like omega_s(1) / sqrt(t) (within 2 %),
/// consistent with the first-principles model having no step-out.
#[test]
fn a3_homotopy_the_hopf_step_out_arrives_from_infinite_frequency() {
    use nanoswim::analysis::{a3_homotopy, CurveParam, SwimmerProblem2};
    use nanoswim::continuation::codim2::Freeze;
    use nanoswim::continuation::{continuation, BifurcationKind, ContinuationSettings};
    let sw = swimmer(0.4, ModelVariant::PaperPrinted);
    let ts = [0.25, 0.5, 0.75, 1.0];
    let c = a3_homotopy(&sw, &ts, 500.0).unwrap();
    eprintln!("a3 homotopy: {} points, at {:?}, limit {:?}", c.points.len(), c.at.iter().map(|p| (p.value, p.omega, p.l1)).collect::<Vec<_>>(), c.search_limit);
    assert!(c.special.is_empty(), "{:?}", c.special);
    assert!(c.points.iter().all(|p| p.kind == "hopf" && p.l1.unwrap() < 0.0));
    assert_eq!(c.at.len(), ts.len());
    let d = bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap();
    let StepOut::Hopf { omega: w1, .. } = d.step_out else { panic!("{:?}", d.step_out) };
    let at1 = c.at.iter().find(|p| (p.value - 1.0).abs() < 1e-12).unwrap();
    assert!((at1.omega - w1).abs() <= 1e-7 * w1, "{} vs {w1}", at1.omega);
    // one-parameter runs at fixed t, chained down from the printed Hopf point
    let bif = d.stable_helical().unwrap().branch.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Hopf).min_by(|a, b| (a.point.omega - w1).abs().total_cmp(&(b.point.omega - w1).abs())).unwrap().clone();
    let problem = SwimmerProblem2::with_param(&sw, CurveParam::A3, bif.chart).unwrap();
    let (mut x, mut w) = (bif.raw.x, bif.raw.p);
    for t in [0.75, 0.5, 0.25] {
        let frozen = Freeze::first(&problem, t);
        let cs = ContinuationSettings { p_min: w.ln() - 0.01, p_max: w.ln() + 1.0, ds: 0.01, ds_max: 0.05, ..Default::default() };
        let branch = continuation(&frozen, &x, w.ln(), cs).unwrap();
        let h = branch.bifurcations.iter().find(|b| b.kind == BifurcationKind::Hopf).unwrap_or_else(|| panic!("t {t}: no Hopf point"));
        let wh = h.p.exp();
        let on_curve = c.at.iter().find(|p| (p.value - t).abs() < 1e-12).unwrap();
        assert!((on_curve.omega - wh).abs() <= 1e-7 * wh, "t {t}: curve {} vs one-parameter {wh}", on_curve.omega);
        (x, w) = (h.x, wh);
    }
    // towards t = 0: omega_s sqrt(t) -> omega_s(1)
    let last = c.points.iter().min_by(|a, b| a.value.total_cmp(&b.value)).unwrap();
    assert!(last.omega > 500.0 && c.search_limit.as_ref().is_some_and(|(_, r)| r.contains("omega")), "{last:?} {:?}", c.search_limit);
    assert!((last.omega * last.value.sqrt() / w1 - 1.0).abs() < 0.02, "{last:?}");
    // the first-principles model itself has no step-out
    let fp = bifurcation_diagram(&swimmer(0.4, ModelVariant::FirstPrinciples), &DiagramSettings::default()).unwrap();
    assert!(matches!(fp.step_out, StepOut::NotFound { .. }), "{:?}", fp.step_out);
}

/// The a_3 homotopy deep into high frequency: at t = 0.1, 0.02, 0.01
/// (omega up to about 365) the curve's requested points agree with the
/// Hopf points that the one-parameter engine finds at each fixed t
/// (`a3_one_parameter_hopf`, continuation in ln omega with Hopf detection)
/// to 1e-7; at t = 1 the curve's crossing frequency |Im lambda| (continued in
/// the field's time units and scaled back) is the one-parameter diagram's to 1e-7.
#[test]
fn a3_homotopy_matches_the_one_parameter_engine_at_high_frequency() {
    use nanoswim::analysis::{a3_homotopy, a3_one_parameter_hopf};
    let sw = swimmer(0.4, ModelVariant::PaperPrinted);
    let ts = [1.0, 0.5, 0.1, 0.02, 0.01];
    let c = a3_homotopy(&sw, &ts, 500.0).unwrap();
    let checks = a3_one_parameter_hopf(&sw, &ts).unwrap();
    assert_eq!(checks.len(), ts.len());
    for h in &checks {
        let p = c.at.iter().find(|p| (p.value - h.t).abs() <= 1e-9 * h.t).unwrap_or_else(|| panic!("t {}: no curve point in {:?}", h.t, c.at));
        assert!((p.omega - h.omega).abs() <= 1e-7 * h.omega, "t {}: curve {} vs one-parameter {}", h.t, p.omega, h.omega);
    }
    assert!(checks.last().unwrap().omega > 300.0, "{checks:?}");
    let d = bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap();
    let StepOut::Hopf { imag, .. } = d.step_out else { panic!("{:?}", d.step_out) };
    let at1 = c.at.iter().find(|p| p.value == 1.0).unwrap();
    let im = at1.imag.unwrap();
    assert!((im - imag).abs() <= 1e-7 * imag, "|Im lambda| {im} vs one-parameter {imag}");
    // decreasing t must be given in order
    assert!(a3_one_parameter_hopf(&sw, &[0.5, 0.75]).is_err());
    assert!(a3_one_parameter_hopf(&sw, &[1.5]).is_err());
}

/// The step-out boundary of the physical (f, eta) map reaches both edges of
/// the map's eta range (0.25 and 3) exactly, where it is the fold that the
/// one-parameter diagram of the swimmer with that tail finds (to 1e-7).
#[test]
fn physical_eta_map_step_out_reaches_the_edges_of_the_map() {
    use nanoswim::analysis::{design_map, MapAxis, MapSettings};
    use nanoswim::model::PhysicalParams;
    let pp = PhysicalParams::paper_nominal();
    let units = pp.units().unwrap();
    let v = ModelVariant::PaperPrinted;
    let s = MapSettings::paper(MapAxis::Eta, 4, v);
    let m = design_map(&pp, &s).unwrap();
    let b = m.boundaries.iter().find(|b| b.name == "step-out").unwrap_or_else(|| panic!("{:?}", m.notes));
    assert_eq!(b.kind, "fold");
    let (first, last) = (b.points.first().unwrap(), b.points.last().unwrap());
    for (&(f, eta), edge) in [(first, s.y.0), (last, s.y.1)] {
        assert!((eta - edge).abs() <= 1e-12 * edge, "the curve ends at eta = {eta}, not at {edge}");
        let sw = Swimmer::new(MapAxis::Eta.set(&pp, edge).to_params(1.0).unwrap(), v).unwrap();
        match bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap().step_out {
            StepOut::Fold { omega, .. } => {
                let f1 = units.hz(omega);
                assert!((f - f1).abs() <= 1e-7 * f1, "eta {edge}: curve {f} Hz vs one-parameter {f1} Hz");
            }
            other => panic!("eta {edge}: {other:?}"),
        }
    }
}

/// `nanoswim curve step-out --param a3`: the requested point is the Hopf
/// point the one-parameter engine finds at that t, the keys are those of
/// the other curves (Hopf points with `l1` and `imag`), the model the
/// printed one it starts from; a range other than [0, 1] is a one-line error.
#[test]
fn cli_curve_a3_json() {
    use nanoswim::analysis::a3_one_parameter_hopf;
    let v = curve_json(&["curve", "step-out", "--param", "a3", "--from", "0", "--to", "1", "--at", "0.5", "--json"]);
    assert_eq!(v["param"], "a3");
    assert_eq!(v["model"], "paper-printed");
    assert_eq!(v["curves"], 1);
    let at = &v["at"][0];
    assert_eq!(at["type"], "hopf");
    assert!(at["l1"].as_f64().unwrap() < 0.0 && at["imag"].as_f64().unwrap() > 0.0, "{at}");
    let h = a3_one_parameter_hopf(&swimmer(0.4, ModelVariant::PaperPrinted), &[0.5]).unwrap()[0];
    let w = at["omega"].as_f64().unwrap();
    assert!((w - h.omega).abs() <= 1e-7 * h.omega, "{w} vs {}", h.omega);
    assert!(v["search_limit"].as_f64().unwrap() < 0.01 && v["reason"].as_str().unwrap().contains("omega"), "{v}");
    for args in [["curve", "step-out", "--param", "a3", "--from", "0", "--to", "2", "--json"], ["curve", "omega0", "--param", "a3", "--from", "0", "--to", "1", "--json"]] {
        let (code, _, err) = cli::run(&args);
        assert_ne!(code, 0);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

/// The swimmer's closed-form `J = [f_x | f_{ln omega} | f_p2]`
/// (`Problem2::jacobian2`, the chain rule through the body balance) against
/// `Dual64` sweeps of its residual, and its `Dual64` pass along a direction
/// `v` (the second derivatives `(f_x)_ζ v` of the curve systems, by the
/// symmetry of second derivatives) against `HyperDual64` passes of the
/// residual with `ε₁` on `ζ` and `ε₂` along `v` (the path it replaces), both
/// to 1e-12 relative: `alpha`, `h` and the `a_3` blend, with and without the `f / omega`
/// scaling, both model variants, two charts.
#[test]
fn swimmer_jacobian2_and_its_second_derivatives_match_dual_passes() {
    use nalgebra::Vector4;
    use nanoswim::analysis::{CurveParam, SwimmerProblem2};
    use nanoswim::continuation::codim2::Problem2;
    use nanoswim::model::ExpChart;
    use num_dual::{Dual64, HyperDual64};
    let charts = [ExpChart::planar(), ExpChart::new(nanoswim::model::chart::euler_zxz(0.3, 1.1, -0.4))];
    let v = [0.3, -0.7, 0.45, 1.1];
    let mut checked = 0;
    for variant in ModelVariant::ALL {
        let sw = swimmer(0.4, variant);
        for chart in &charts {
            for (param, p2) in [(CurveParam::Alpha, 0.4f64.ln()), (CurveParam::H, 0.2), (CurveParam::A3, 0.7)] {
                for per_omega in [false, true] {
                    let mut pr = SwimmerProblem2::with_param(&sw, param, *chart).unwrap();
                    pr.per_omega = per_omega;
                    for (x, p1) in [(Vector4::new(0.1, -0.2, 0.3, 0.4), 1.5f64.ln()), (Vector4::new(1e-3, 0.5, -1.2, -1.3), 40f64.ln())] {
                        let (f, j) = pr.jacobian2(&x, p1, p2).unwrap();
                        let f0 = pr.residual2(&x, p1, p2);
                        assert!((f - f0).amax() <= 1e-13 * f0.amax().max(1.0), "f {f} vs {f0}");
                        // first derivatives: one Dual64 sweep per unknown
                        let seed = |k: usize| {
                            let xd = x.map_with_location(|i, _, a| Dual64::new(a, if i == k { 1.0 } else { 0.0 }));
                            (xd, Dual64::new(p1, if k == 4 { 1.0 } else { 0.0 }), Dual64::new(p2, if k == 5 { 1.0 } else { 0.0 }))
                        };
                        let scale = j.iter().fold(0.0f64, |m, a| m.max(a.abs()));
                        for k in 0..6 {
                            let (xd, a, b) = seed(k);
                            let col = pr.residual2(&xd, a, b);
                            for i in 0..4 {
                                assert!((j[i * 6 + k] - col[i].eps).abs() <= 1e-12 * scale, "{variant:?} {param:?} J[{i},{k}] {} vs {}", j[i * 6 + k], col[i].eps);
                            }
                        }
                        // second derivatives along v: one Dual64 pass of J at x + eps v
                        let xv = x.map_with_location(|i, _, a| Dual64::new(a, v[i]));
                        let (_, jv) = pr.jacobian2(&xv, Dual64::from_re(p1), Dual64::from_re(p2)).unwrap();
                        let k2: Vec<f64> = jv.iter().map(|d| d.eps).collect();
                        let scale2 = k2.iter().fold(0.0f64, |m, a| m.max(a.abs()));
                        assert!(scale2 > 0.0);
                        for k in 0..6 {
                            let mut xh = x.map(HyperDual64::from_re);
                            for i in 0..4 {
                                xh[i].eps2 = v[i];
                            }
                            let (mut a, mut b) = (HyperDual64::from_re(p1), HyperDual64::from_re(p2));
                            match k {
                                4 => a.eps1 = 1.0,
                                5 => b.eps1 = 1.0,
                                _ => xh[k].eps1 = 1.0,
                            }
                            let r = pr.residual2(&xh, a, b);
                            for i in 0..4 {
                                let (ours, hyper) = (k2[i * 6 + k], r[i].eps1eps2);
                                assert!((ours - hyper).abs() <= 1e-12 * scale2, "{variant:?} {param:?} per_omega {per_omega}: (f_x)_{k} v [{i}] {ours} vs {hyper}");
                            }
                        }
                        checked += 1;
                    }
                }
            }
        }
    }
    assert_eq!(checked, 48);
    // parameters that enter the resistance have no closed form here
    let sw = Swimmer::new(Params::slender(0.4, 1.0, 1.0, 0.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let eta = SwimmerProblem2::with_param(&sw, CurveParam::Eta, ExpChart::planar()).unwrap();
    assert!(eta.jacobian2(&Vector4::new(0.1, 0.2, 0.3, 0.4), 0.0, 0.0).is_none());
}

/// The printed model's Hopf step-out curve in (ln omega, ln alpha) with the
/// closed-form second derivatives (`jacobian2`) and with the problem's
/// residual alone (hyper-dual passes): the same requested points to 1e-10.
#[test]
fn hopf_curve_with_closed_form_second_derivatives_matches_the_hyper_dual_path() {
    use nalgebra::{Const, Vector4};
    use nanoswim::analysis::SwimmerProblem2;
    use nanoswim::continuation::codim2::{continue_curve, CurveKind, CurveSettings, CurveStart, Problem2};
    use nanoswim::continuation::{BifurcationKind, DualScalar};
    struct ResidualOnly<'a>(&'a SwimmerProblem2);
    impl Problem2 for ResidualOnly<'_> {
        type N = Const<4>;
        fn dim(&self) -> Const<4> {
            Const::<4>
        }
        fn residual2<D: DualScalar>(&self, x: &Vector4<D>, p1: D, p2: D) -> Vector4<D> {
            self.0.residual2(x, p1, p2)
        }
    }
    let sw = swimmer(0.4, ModelVariant::PaperPrinted);
    let d = bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap();
    let w = d.step_out.omega().unwrap();
    let bif = d.stable_helical().unwrap().branch.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Hopf).min_by(|a, b| (a.point.omega - w).abs().total_cmp(&(b.point.omega - w).abs())).unwrap().clone();
    let problem = SwimmerProblem2::new(&sw, bif.chart).unwrap();
    let start = CurveStart { x: bif.raw.x, p1: bif.raw.p.ln(), p2: 0.4f64.ln(), omega: bif.hopf.unwrap().omega };
    let mut s = CurveSettings::default();
    (s.continuation.p_min, s.continuation.p_max) = (0.3f64.ln(), 0.6f64.ln());
    s.continuation.ds_max = 0.05;
    s.at_p2 = vec![0.35f64.ln(), 0.5f64.ln()];
    let a = continue_curve(&problem, CurveKind::Hopf, &start, &s, true).unwrap();
    let b = continue_curve(&ResidualOnly(&problem), CurveKind::Hopf, &start, &s, true).unwrap();
    assert_eq!(a.at.len(), 2);
    assert_eq!(a.at.len(), b.at.len());
    for (p, q) in a.at.iter().zip(&b.at) {
        assert!((p.p2 - q.p2).abs() <= 1e-12);
        assert!((p.p1 - q.p1).abs() <= 1e-10 * p.p1.abs(), "{} vs {}", p.p1, q.p1);
        assert!((p.x - q.x).amax() <= 1e-10, "{} vs {}", p.x, q.x);
        let (l, m) = (p.l1.unwrap(), q.l1.unwrap());
        assert!((l - m).abs() <= 1e-8 * l.abs(), "{l} vs {m}");
    }
}

/// The drag homotopy's Hopf curve turns back in s at a located fold of its
/// augmented system: the same turn to 1e-8 from two runs with different
/// step sizes; the largest s of every computed point lies below it; and
/// the cubic fit through the points agrees within the fit's error.
#[test]
fn drag_homotopy_turn_is_located_independent_of_the_steps() {
    use nanoswim::analysis::{drag_homotopy, CurveParam};
    use nanoswim::model::PhysicalParams;
    let pp = PhysicalParams::paper_nominal();
    let sph = pp.to_params(1.0).unwrap().drag;
    let sw = Swimmer::new(Params::slender(pp.alpha(), 1.0, 1.0, 0.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let h = drag_homotopy(&sw, &sph, &[], 100.0).unwrap();
    let t = h.hopf_turn.expect("a located turn");
    let mut s = SwimmerCurveSettings::for_param(CurveParam::Drag(sph), 0.0, 1.0);
    s.omega_max = 100.0;
    s.locate_turns = true;
    s.continuation.ds = 0.005;
    s.continuation.ds_max = 0.04;
    let fine = step_out_curve(&sw, 0.0, &s).unwrap();
    assert_eq!(fine.turns.len(), 1, "{:?}", fine.turns);
    let u = &fine.turns[0];
    eprintln!("turn {t:?} fine {u:?} fit {:?}", h.hopf_turn_fit);
    assert!((u.value - t.s).abs() <= 1e-8 * t.s, "{} vs {}", u.value, t.s);
    assert!((u.omega - t.omega).abs() <= 1e-8 * t.omega, "{} vs {}", u.omega, t.omega);
    // a maximum of s along the curve
    for c in [&h.hopf, &fine] {
        let top = c.points.iter().map(|p| p.value).fold(f64::NEG_INFINITY, f64::max);
        assert!(top <= t.s * (1.0 + 1e-12), "{top} vs {}", t.s);
        assert!(top >= t.s * (1.0 - 1e-2), "{top} vs {}", t.s);
    }
    // the least-squares cubic through the points around the turn (its own error: about 1e-4 in s, 1e-3 in omega)
    let fit = h.hopf_turn_fit.unwrap();
    assert!((fit.s - t.s).abs() <= 2e-4 * t.s, "{fit:?} vs {t:?}");
    assert!((fit.omega - t.omega).abs() <= 1e-3 * t.omega, "{fit:?} vs {t:?}");
}
