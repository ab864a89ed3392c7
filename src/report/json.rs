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
/// `"bound"`, `"no_stable_branch"`) and `family` (the helical family of the
/// step-out and the optima, e.g. `"{1+}"`, `+` swimming towards `+z`; `null` if none).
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
/// while the motion was still changing, the regime then being provisional).
pub fn simulation_json(r: &SimulationReport) -> Value {
    json!({
        "settled": r.settled,
        "regime": r.regime.name(),
        "vz_um_s": num(Some(r.vz_um_s)),
        "slip_hz": num(Some(r.slip_hz)),
        "delta": num(Some(r.delta)),
        "theta": num(Some(r.theta)),
        "beta": num(r.beta),
    })
}
