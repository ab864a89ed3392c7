//! Where the printed model's Hopf-born orbit families go (soft step-out at
//! alpha = 0.4, hard at alpha = 0.05): the fold of cycles of the soft family
//! located at two meshes (independent discretisations), and the direction
//! and stability of the families against the sign of l1.

use nanoswim::analysis::orbit::{hopf_orbit_family, summarize};
use nanoswim::continuation::periodic::{CycleBifurcation, CycleBifurcationKind, OrbitSettings};
use nanoswim::model::{ModelVariant, Params, Swimmer};

/// docs/periodic.md quotes `q` (line breaks read as spaces).
fn quoted(q: &str) {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/periodic.md"))
        .unwrap()
        .replace("\n  ", " ")
        .replace('\n', " ");
    assert!(text.contains(q), "docs/periodic.md quotes: {q}");
}

/// `re ± im i` of the complex pair among `mu`, to `prec` digits.
fn pair(mu: &[nalgebra::Complex<f64>], prec: usize) -> String {
    let c = mu.iter().find(|m| m.im > 0.0).unwrap();
    format!("{:.prec$} ± {:.prec$}i", c.re, c.im)
}

/// The first fold of cycles among `bifs`: located, with a multiplier at +1
/// (to 1e-5: at a fold +1 is a double multiplier, a Jordan block, which a
/// discretisation error e splits into 1 ± O(√e)).
fn fold_of(bifs: &[CycleBifurcation], what: &str) -> CycleBifurcation {
    let fold = bifs
        .iter()
        .find(|b| b.kind == CycleBifurcationKind::Fold)
        .unwrap_or_else(|| panic!("{what}: no fold of cycles"));
    assert!(
        fold.located,
        "{what}: fold bracketed to {}",
        fold.location_error
    );
    let m = fold.multipliers.as_ref().unwrap();
    let mu = m
        .nontrivial
        .iter()
        .min_by(|a, b| (*a - 1.0).norm().total_cmp(&(*b - 1.0).norm()))
        .unwrap();
    assert!(
        (mu - 1.0).norm() < 1e-5,
        "{what}: critical multiplier {mu} (all {:?})",
        m.nontrivial
    );
    fold.clone()
}

/// Two computations of a fold (`omega`, period) agree to 1e-6 relative.
fn same_fold(a: (f64, f64), b: (f64, f64), what: &str) {
    assert!(
        (a.0 - b.0).abs() < 1e-6 * b.0,
        "{what}: fold omega {} vs {}",
        a.0,
        b.0
    );
    assert!(
        (a.1 - b.1).abs() < 1e-6 * b.1,
        "{what}: fold period {} vs {}",
        a.1,
        b.1
    );
}

fn printed(alpha: f64) -> Swimmer {
    Swimmer::new(
        Params::paper_simplified(alpha, 1.0).unwrap(),
        ModelVariant::PaperPrinted,
    )
    .unwrap()
}

/// The soft family (alpha = 0.4) is stable from omega_s up to a fold of
/// cycles, where one multiplier passes through +1 and the family turns back
/// unstable. The fold's `omega` and period on an adapted mesh of NTST = 40
/// and on a uniform mesh of NTST = 160 (NCOL = 4) agree to 1e-6 relative;
/// its critical multiplier is +1.
#[test]
fn alpha_0_4_family_ends_stable_at_a_fold_of_cycles() {
    let sw = printed(0.4);
    let mut folds = Vec::new();
    let mut omega_s = 0.0;
    for (ntst, adapt) in [(40, 5), (160, 0)] {
        let settings = OrbitSettings {
            ntst,
            ncol: 4,
            max_steps: 130,
            ds: 0.01,
            ds_max: 0.2,
            p_min: 0.0,
            adapt_every: adapt,
            ..Default::default()
        };
        let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings).unwrap();
        let fold = fold_of(&fam.bifurcations, &format!("NTST {ntst}"));
        let m = fold.multipliers.as_ref().unwrap();
        // before the fold: stable orbits beyond omega_s; after it: unstable
        let before = &fam.orbits[..=fold.step];
        assert!(
            before
                .iter()
                .all(|o| o.omega >= fam.omega_s && o.slips == 0),
            "NTST {ntst}: forward, no slip"
        );
        assert!(
            before[1..].iter().all(|o| o.stable),
            "NTST {ntst}: stable up to the fold"
        );
        let after = &fam.orbits[fold.step + 2..];
        assert!(
            after.len() > 5
                && after
                    .iter()
                    .all(|o| o.multipliers[0].re > 1.0 && o.omega < fold.orbit.p),
            "NTST {ntst}: turns back past the fold, a multiplier above 1"
        );
        assert!(
            !after.last().unwrap().stable,
            "NTST {ntst}: unstable past the fold"
        );
        folds.push((fold.orbit.p, fold.orbit.period));
        omega_s = fam.omega_s;
        if ntst == 160 {
            let o = summarize(&sw, &fam.orbits[0].chart, &fold.orbit).unwrap();
            quoted(&format!(
                "fold of cycles at `omega = {:.5}`** (period {:.6}, multipliers `+1` and `{}`; `delta` in `[{:.3}, {:.3}]`, `theta` in `[{:.3}, {:.3}]`, mean `V_z = {:.2e}`)",
                fold.orbit.p, fold.orbit.period, pair(&m.nontrivial, 5), o.delta_range.0, o.delta_range.1, o.theta_range.0, o.theta_range.1, o.mean_vz
            ));
        }
    }
    let (a, b) = (folds[0], folds[1]);
    same_fold(a, b, "NTST 40 (adapted) vs 160 (uniform)");
    // the fold lies well beyond omega_s: the small stable orbits of the soft
    // step-out grow until they meet the unstable ones
    assert!(
        b.0 > 1.5 * omega_s,
        "fold at omega {} vs omega_s {omega_s}",
        b.0
    );
}

/// The hard family (alpha = 0.05, l1 > 0) goes backward from omega_s and is
/// unstable through a real multiplier above 1 all along.
#[test]
fn alpha_0_05_family_is_unstable_below_omega_s() {
    let sw = printed(0.05);
    let settings = OrbitSettings {
        ntst: 24,
        ncol: 4,
        max_steps: 30,
        ds: 0.01,
        ds_max: 0.2,
        p_min: 0.0,
        ..Default::default()
    };
    let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings).unwrap();
    assert!(fam.hopf.l1.unwrap() > 0.0);
    for o in &fam.orbits[1..] {
        assert!(
            o.omega < fam.omega_s && o.slips == 0,
            "omega {} vs omega_s {}",
            o.omega,
            fam.omega_s
        );
        let mu = o.multipliers[0];
        assert!(
            !o.stable && mu.im == 0.0 && mu.re > 1.0,
            "omega {}: {:?}",
            o.omega,
            o.multipliers
        );
    }
}

/// Beyond the hard step-out (alpha = 0.05) the swimmer settles on a stable
/// orbit with one slip per period (found by simulation at 1.02 omega_s).
/// Continued up in omega it stays stable to a fold of cycles; the fold's
/// `omega` and period at NTST = 80 and NTST = 100 (each on its own adapted
/// mesh) agree to 1e-6 relative, and its critical multiplier is +1 (to 1e-5:
/// at a fold +1 is a double multiplier, split by O(√e) by an error e).
/// Continued down it stays stable below 0.8 omega_s: the hysteresis window
/// of the hard step-out.
#[test]
fn alpha_0_05_one_slip_orbit_beyond_the_hard_step_out() {
    use nanoswim::analysis::orbit::continue_orbit_family;
    use nanoswim::analysis::{asynchronous_motion, AsynchronousSettings, MotionKind};
    use nanoswim::continuation::Direction;
    let omega_s = 15.088008871; // the Hopf step-out at alpha = 0.05 (checked in analysis_curves)
    let sw = printed(0.05);
    let m = asynchronous_motion(
        &sw.with_omega(1.02 * omega_s).unwrap(),
        &AsynchronousSettings::default(),
    )
    .unwrap();
    assert_eq!(m.kind, MotionKind::Periodic, "{}", m.reason);
    let o = m.orbit.unwrap();
    assert!(
        o.slips == 1 && o.stable && o.trivial_multiplier_error < 1e-8,
        "{} slips, {:?}",
        o.slips,
        o.multipliers
    );
    let real = o.multipliers.iter().find(|m| m.im == 0.0).unwrap().re;
    quoted(&format!(
        "period {:.5}, mean `V_z = {:.3e}`, multipliers `{}` and `{real:.4}`, `delta` in `[{:.3}, {:.3}]`, `theta` in `[{:.3}, {:.3}]`",
        o.period, o.mean_vz, pair(&o.multipliers, 4), o.delta_range.0, o.delta_range.1, o.theta_range.0, o.theta_range.1
    ));
    let mut folds = Vec::new();
    for ntst in [80, 100] {
        let st = OrbitSettings {
            ntst,
            ncol: 4,
            max_steps: 22,
            ds: 0.01,
            ds_max: 2.0,
            p_min: 0.0,
            adapt_every: 5,
            direction: Direction::Forward,
            ..Default::default()
        };
        let fam = continue_orbit_family(&sw, &o, st).unwrap();
        let fold = fold_of(&fam.bifurcations, &format!("NTST {ntst}"));
        assert!(
            fam.orbits[..=fold.step]
                .iter()
                .all(|o| o.stable && o.slips == 1),
            "NTST {ntst}: stable one-slip orbits up to the fold"
        );
        folds.push((fold.orbit.p, fold.orbit.period));
        if ntst == 100 {
            let m = fold.multipliers.as_ref().unwrap();
            quoted(&format!(
                "fold of cycles at `omega = {:.5}`** (period {:.6}, multipliers `+1` and `{}`)",
                fold.orbit.p,
                fold.orbit.period,
                pair(&m.nontrivial, 5)
            ));
        }
    }
    let b = folds[1];
    same_fold(folds[0], b, "NTST 80 vs 100");
    assert!(b.0 > 1.3 * omega_s, "fold at omega {}", b.0);
    let st = OrbitSettings {
        ntst: 80,
        ncol: 4,
        max_steps: 30,
        ds: 0.01,
        ds_max: 2.0,
        p_min: 0.75 * omega_s,
        adapt_every: 5,
        direction: Direction::Backward,
        ..Default::default()
    };
    let fam = continue_orbit_family(&sw, &o, st).unwrap();
    let low = fam.orbits.last().unwrap();
    assert!(low.omega < 0.8 * omega_s, "reached omega {}", low.omega);
    assert!(
        fam.orbits.iter().all(|o| o.stable && o.slips == 1),
        "stable one-slip orbits down to omega {}",
        low.omega
    );
}

/// Each Hopf-born family, continued until it stops, ends where the orbit's
/// smallest joint angle reaches 0 (aligned slender links, where the printed
/// model is undefined), without a slip and at the `omega` docs/periodic.md
/// quotes (the end depends on the mesh by a few per cent).
#[test]
fn hopf_families_end_where_delta_reaches_zero() {
    use nanoswim::continuation::periodic::OrbitStopReason;
    for (alpha, lo, hi, prec) in [
        (0.05, 8.6, 9.0, 3),
        (0.4, 33.0, 34.5, 3),
        (1.0, 25.5, 27.5, 3),
    ] {
        let sw = printed(alpha);
        let settings = OrbitSettings {
            ntst: 40,
            ncol: 4,
            max_steps: 400,
            ds: 0.01,
            ds_max: 0.2,
            p_min: 0.0,
            adapt_every: 5,
            ..Default::default()
        };
        let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings).unwrap();
        let end = fam.orbits.last().unwrap();
        assert!(
            matches!(fam.stop, OrbitStopReason::Error(_)),
            "alpha {alpha}: stop {:?} at omega {}",
            fam.stop,
            end.omega
        );
        assert!(
            end.delta_range.0 < 0.01 * end.delta_range.1.max(1.0),
            "alpha {alpha}: min delta {} at the end",
            end.delta_range.0
        );
        assert!(
            end.omega > lo && end.omega < hi,
            "alpha {alpha}: ends at omega {}",
            end.omega
        );
        assert!(fam.orbits.iter().all(|o| o.slips == 0));
        assert!(
            fam.orbits[1..]
                .iter()
                .all(|o| o.multipliers[0].re > 1.0 || o.stable),
            "alpha {alpha}"
        );
        quoted(&format!(
            "`l1 = {:+.2e}`, `omega_s = {:.4}`",
            fam.hopf.l1.unwrap(),
            fam.omega_s
        ));
        quoted(&format!(
            "`omega ≈ {:.1}` (period {:.3}, `delta` in `[{:.prec$}, {:.prec$}]`, `theta` in `[{:.2}, {:.2}]`, mean `V_z = {:.1e}`, NTST 40), where `min delta -> 0`",
            end.omega, end.period, end.delta_range.0, end.delta_range.1, end.theta_range.0, end.theta_range.1, end.mean_vz
        ));
    }
}
