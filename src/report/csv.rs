//! Every continued point of a [`Diagram`] as one CSV row (`nanoswim branch --csv`).
//!
//! Columns: `branch` (`tumbling`, `helical+@<omega>` / `helical-@<omega>`
//! with the frequency of the branch point it was switched from), `omega`
//! (`1/t_m`), `beta`, `theta`, `psi`, `delta` (rad), `gimbal_locked`,
//! `stable`, `n_unstable`, `ev1_re, ev1_im, ..., ev4_re, ev4_im` (`1/t_m`),
//! `vz` (`l_1/t_m`), `pitch` (`l_1`), `gamma1`, `gamma2` (rad).

use super::Summary;
use crate::analysis::{Diagram, SwimmerBranch};
use std::fmt::Write as _;

/// The header line (without newline).
pub fn header() -> String {
    let mut h = String::from("branch,omega,beta,theta,psi,delta,gimbal_locked,stable,n_unstable");
    for i in 1..=4 {
        let _ = write!(h, ",ev{i}_re,ev{i}_im");
    }
    h.push_str(",vz,pitch,gamma1,gamma2");
    h
}

/// The labelled branches of a diagram: tumbling first (`tumbling`, then
/// `tumbling-2` for the second tumbling state when it is a branch of its
/// own), then the helical ones (`helical±@<omega of the branch point>`).
pub fn labelled_branches(d: &Diagram) -> Vec<(String, &SwimmerBranch)> {
    let mut out = vec![("tumbling".to_string(), &d.tumbling)];
    if let Some(t2) = &d.tumbling_2 {
        out.push(("tumbling-2".to_string(), t2));
    }
    for h in &d.helical {
        let twin = if h.twin > 0 { "+" } else { "-" };
        out.push((format!("helical{twin}@{:.6}", h.from_omega), &h.branch));
    }
    out
}

/// The whole CSV document (header and one row per continued point).
pub fn diagram_csv(d: &Diagram) -> String {
    branches_csv(&labelled_branches(d))
}

/// The labelled families of a conic diagram (`h != 0`): `helical+#<i>` /
/// `helical-#<i>` by swimming direction (`+`: mean `V_z > 0`), `i` the family's index.
pub fn labelled_families(d: &crate::analysis::ConicDiagram) -> Vec<(String, &SwimmerBranch)> {
    d.families
        .iter()
        .enumerate()
        .map(|(i, f)| (format!("helical{}#{i}", if f.sense > 0 { "+" } else { "-" }), &f.branch))
        .collect()
}

/// The CSV document of a [`Summary`]: the diagram's branches (`h = 0`), or
/// the helical families of the conic diagram (`h != 0`).
pub fn summary_csv(s: &Summary) -> String {
    let list = match (&s.diagram, &s.conic) {
        (Some(d), _) => labelled_branches(d),
        (None, Some(c)) => labelled_families(c),
        (None, None) => Vec::new(),
    };
    branches_csv(&list)
}

/// CSV of labelled branches.
pub fn branches_csv(list: &[(String, &SwimmerBranch)]) -> String {
    let mut s = header();
    s.push('\n');
    for (label, b) in list.iter().map(|(l, b)| (l.as_str(), *b)) {
        for p in &b.points {
            let e = &p.euler;
            let _ = write!(
                s,
                "{label},{},{},{},{},{},{},{},{}",
                p.omega,
                e.first,
                e.theta,
                e.psi,
                p.delta,
                e.gimbal_locked,
                p.stable(),
                p.n_unstable
            );
            for ev in &p.eigenvalues {
                let _ = write!(s, ",{},{}", ev.re, ev.im);
            }
            let _ = writeln!(s, ",{},{},{},{}", p.vz, p.pitch, p.gamma1, p.gamma2);
        }
    }
    s
}

/// One row per simulated frequency of a [`crate::simulate::Sweep`]:
/// `f_hz, omega, regime, vz_um_s, slip_hz, delta, theta, beta, settled,
/// vz_uncertainty_um_s, slip_uncertainty_hz` (`beta` empty where not
/// defined; the last two are the estimated errors of the means, as in
/// `simulate --json`).
pub fn sweep_csv(sw: &crate::simulate::Sweep) -> String {
    let mut s = String::from("f_hz,omega,regime,vz_um_s,slip_hz,delta,theta,beta,settled,vz_uncertainty_um_s,slip_uncertainty_hz\n");
    for p in &sw.points {
        let beta = p.beta.map_or(String::new(), |b| b.to_string());
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{}",
            p.f_hz,
            p.omega,
            p.regime.name(),
            p.vz_um_s,
            p.slip_hz,
            p.delta,
            p.theta,
            beta,
            p.settled,
            p.vz_uncertainty_um_s,
            p.slip_uncertainty_hz
        );
    }
    s
}

/// One row per orbit of a continued family, in continuation order:
/// `omega` (or, with `units`, `f_hz`), `period` (`t_m`; or `period_s`),
/// `slips`, `mean_vz` (`l_1/t_m`; or `mean_vz_um_s`), `stable`,
/// `max_multiplier` (largest `|μ|` of the nontrivial multipliers),
/// `multipliers` (`re+imi` separated by `;`), `trivial_multiplier_error`,
/// `delta_min`, `delta_max`, and `event` (empty for an ordinary point;
/// `fold`, `period-doubling` or `neimark-sacker` for a located bifurcation of cycles).
pub fn orbit_family_csv(rows: &[(crate::analysis::orbit::SwimmerOrbit, &str)], units: Option<&crate::model::Units>) -> String {
    let mut s = String::from(if units.is_some() {
        "f_hz,period_s,slips,mean_vz_um_s,stable,max_multiplier,multipliers,trivial_multiplier_error,delta_min,delta_max,event\n"
    } else {
        "omega,period,slips,mean_vz,stable,max_multiplier,multipliers,trivial_multiplier_error,delta_min,delta_max,event\n"
    });
    for (o, event) in rows {
        let (p, t, v) = match units {
            Some(u) => (u.hz(o.omega), o.period * u.t_m, u.um_per_s(o.mean_vz)),
            None => (o.omega, o.period, o.mean_vz),
        };
        let max = o.multipliers.iter().map(|m| m.norm()).fold(0.0, f64::max);
        let mult: Vec<String> = o.multipliers.iter().map(|m| format!("{}{:+}i", m.re, m.im)).collect();
        let _ = writeln!(
            s,
            "{p},{t},{},{v},{},{max},{},{},{},{},{event}",
            o.slips,
            o.stable,
            mult.join(";"),
            o.trivial_multiplier_error,
            o.delta_range.0,
            o.delta_range.1
        );
    }
    s
}
