//! JSON records of [`Summary`] and [`PhysicalSummary`]. Missing values
//! (no tumbling, no step-out, non-finite numbers) are `null`.

use super::{PhysicalSummary, Summary};
use crate::simulate::SimulationReport;
use serde_json::{json, Value};

fn num(x: Option<f64>) -> Value {
    match x {
        Some(v) if v.is_finite() => json!(v),
        _ => Value::Null,
    }
}

/// The `nanoswim summary --json` object, with exactly the keys `alpha`,
/// `eta`, `h`, `model`, `omega_0`, `delta_at_omega_0`, `step_out` (`null` or
/// `{omega, kind, delta, imag, located, accuracy}`), `omega_v`, `v_max`,
/// `omega_z`, `pitch_max`, `search_limit` (nondimensional: `1/t_m`,
/// `l_1/t_m`, `l_1`, rad), `search_reason` (`"found"`, `"asymptotic"`,
/// `"bound"`, `"precision"`, `"no_stable_branch"`), `family` (the helical family of the
/// step-out and the optima, e.g. `"{1+}"`, `+` swimming towards `+z`; `null` if none)
/// and `branch_points` (`h = 0`: every branch point of planar tumbling with a
/// helical pair born there, `{omega, delta, tumbling (1 or 2: the second
/// tumbling state T2), helical_unstable}`, ascending in `omega`).
pub fn summary_json(s: &Summary) -> Value {
    let step_out = match &s.step_out {
        None => Value::Null,
        Some(so) => {
            json!({
                "omega": num(Some(so.omega)),
                "kind": so.kind,
                "delta": num(Some(so.delta)),
                "imag": num(so.imag),
                "located": so.located,
                "accuracy": num(Some(so.accuracy)),
            })
        }
    };
    json!({
        "alpha": num(Some(s.alpha)),
        "eta": num(Some(s.eta)),
        "h": num(Some(s.h)),
        "model": s.model.name(),
        "omega_0": num(s.omega_0),
        "delta_at_omega_0": num(s.delta_at_omega_0),
        "step_out": step_out,
        "omega_v": num(s.omega_v),
        "v_max": num(s.v_max),
        "omega_z": num(s.omega_z),
        "pitch_max": num(s.pitch_max),
        "search_limit": num(Some(s.search_limit)),
        "search_reason": s.search_reason,
        "family": s.family,
        "branch_points": s.branch_points.iter().map(|b| json!({
            "omega": num(Some(b.omega)),
            "delta": num(Some(b.delta)),
            "tumbling": b.tumbling,
            "helical_unstable": b.helical_unstable,
        })).collect::<Vec<_>>(),
    })
}

/// The `nanoswim physical --json` object, with exactly the keys `alpha`,
/// `t_m_s` (s), `f_0_hz`, `step_out_hz` (`null` if none), `step_out_kind`
/// (`"hopf"`, `"fold"`, `"none"`), `v_max_um_s` (um/s), `f_v_hz`,
/// `pitch_max_um` (um per field cycle), `f_z_hz`.
pub fn physical_json(p: &PhysicalSummary) -> Value {
    json!({
        "alpha": num(Some(p.summary.alpha)),
        "t_m_s": num(Some(p.t_m_s())),
        "f_0_hz": num(p.f_0_hz()),
        "step_out_hz": num(p.step_out_hz()),
        "step_out_kind": p.step_out_kind(),
        "v_max_um_s": num(p.v_max_um_s()),
        "f_v_hz": num(p.f_v_hz()),
        "pitch_max_um": num(p.pitch_max_um()),
        "f_z_hz": num(p.f_z_hz()),
    })
}

/// The `nanoswim simulate --json` object (issue 5), with exactly the keys
/// `regime` (`"tumbling"`, `"helical"`, `"asynchronous"`), `vz_um_s` (mean
/// swimming speed, um/s), `slip_hz` (phase slip rate, Hz), `delta`, `theta`
/// (final joint angle and tilt, rad) and `beta` (final phase, rad; `null`
/// where it is not defined), as reported by [`crate::simulate::simulate`];
/// plus `settled` (boolean: `false` when the run reached its time limit
/// while the motion was still changing, the regime then being provisional,
/// or, for asynchronous motion, before its means converged to the run's
/// `mean_tol`) and `vz_uncertainty_um_s`, `slip_uncertainty_hz` (estimated
/// errors of the means, [`crate::simulate::RunResult::uncertainty`]).
pub fn simulation_json(r: &SimulationReport) -> Value {
    json!({
        "settled": r.settled,
        "regime": r.regime.name(),
        "vz_um_s": num(Some(r.vz_um_s)),
        "slip_hz": num(Some(r.slip_hz)),
        "delta": num(Some(r.delta)),
        "theta": num(Some(r.theta)),
        "beta": num(r.beta),
        "vz_uncertainty_um_s": num(Some(r.vz_uncertainty_um_s)),
        "slip_uncertainty_hz": num(Some(r.slip_uncertainty_hz)),
    })
}

/// The record of `nanoswim orbit` (dimensionless): `omega`, `kind`
/// (`periodic` | `quasi-periodic` | `none`), `reason`, and for a computed
/// orbit `period` (`t_m`), `slips` (turns behind the field per period),
/// `slip_rate` (turns per `t_m`, negative: lagging), `mean_vz` (`l_1/t_m`,
/// the branches' sign convention), `floquet` (the nontrivial multipliers as
/// `{re, im}`), `trivial_multiplier_error`, `stable`, `delta_range`,
/// `theta_range` (`[min, max]`, rad); `sampled` holds the long-time means of
/// the integration that found it (`time`, `mean_vz`, `mean_vz_error`, `slip_rate`).
pub fn orbit_json(omega: f64, m: &crate::analysis::AsynchronousMotion) -> Value {
    let o = m.orbit.as_ref();
    json!({
        "omega": omega,
        "kind": m.kind.name(),
        "reason": m.reason,
        "period": num(o.map(|o| o.period)),
        "slips": o.map(|o| o.slips),
        "slip_rate": num(o.map(|o| o.slip_rate)),
        "mean_vz": num(o.map(|o| o.mean_vz)),
        "floquet": o.map(|o| floquet(&o.multipliers)),
        "trivial_multiplier_error": num(o.map(|o| o.trivial_multiplier_error)),
        "stable": o.map(|o| o.stable),
        "delta_range": o.map(|o| [o.delta_range.0, o.delta_range.1]),
        "theta_range": o.map(|o| [o.theta_range.0, o.theta_range.1]),
        "sampled": {
            "time": m.sampled.time,
            "mean_vz": num(Some(m.sampled.mean_vz)),
            "mean_vz_error": num(Some(m.sampled.mean_vz_error)),
            "slip_rate": num(Some(m.sampled.slip_rate)),
        },
    })
}

/// The record of `nanoswim orbit --f-hz` (physical units): `f_hz`,
/// `period_s`, `slip_hz` (negative: lagging, as `simulate`'s), `mean_vz_um_s`,
/// `sampled_vz_um_s`, `sampled_vz_error_um_s`, `t_m_s`, and the
/// dimensionless record's `kind`, `reason`, `slips`, `floquet`, `stable`,
/// `delta_range`, `theta_range`, `omega`.
pub fn orbit_physical_json(f_hz: f64, units: &crate::model::Units, omega: f64, m: &crate::analysis::AsynchronousMotion) -> Value {
    let o = m.orbit.as_ref();
    let mut v = orbit_json(omega, m);
    let extra = json!({
        "f_hz": f_hz,
        "t_m_s": units.t_m,
        "period_s": num(o.map(|o| o.period * units.t_m)),
        "slip_hz": num(o.map(|o| o.slip_rate / units.t_m)),
        "mean_vz_um_s": num(o.map(|o| units.um_per_s(o.mean_vz))),
        "sampled_vz_um_s": num(Some(units.um_per_s(m.sampled.mean_vz))),
        "sampled_vz_error_um_s": num(Some(units.um_per_s(m.sampled.mean_vz_error))),
    });
    if let (Some(obj), Value::Object(add)) = (v.as_object_mut(), extra) {
        for k in ["period", "slip_rate", "mean_vz", "sampled"] {
            obj.remove(k);
        }
        obj.extend(add);
    }
    v
}

fn floquet(m: &[nalgebra::Complex<f64>]) -> Value {
    Value::Array(m.iter().map(|c| json!({ "re": c.re, "im": c.im })).collect())
}
