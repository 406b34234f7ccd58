//! `cacn.detect`: the per-time, per-pair detection table of `cacn detect`, as dicts.

use std::path::{Path, PathBuf};

use cacn::detect::AlertThresholds;
use cacn::detect_table::{DetectRow, each_daa_row, each_scenario_row, scenario_table_budget};
use cacn::formats::daa::load_daa;
use cacn::geo::Ellipsoid;
use cacn::scenario::{MAX_DISTANCE_M, MAX_HORIZON_S};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{bad_input, located, scenario_error};
use crate::run::scenario_arg;

/// The detection table of a scenario (a `cacn.Scenario` or a `.toml`/`.json` path, flown
/// without resolution) or of a DAIDALUS `.daa` trace: one dict per time and pair with the
/// columns of `cacn detect`'s CSV (`t, a, b, range_h_m, range_z_m, closure_h_mps,
/// closure_z_mps, tcpa_s, dcpa_m, tau_mod_s, tcoa_s, ta`; undefined cells `None`).
/// `dmod_m`, `zthr_m`, `t_ta_s` override the thresholds; `earth` is `"daidalus"` (the
/// sphere of DAIDALUS) or `"wgs84"` for geographic traces.
#[pyfunction]
#[pyo3(signature = (source, dmod_m = None, zthr_m = None, t_ta_s = None, earth = "daidalus"))]
pub fn detect<'py>(
    py: Python<'py>,
    source: &Bound<'py, PyAny>,
    dmod_m: Option<f64>,
    zthr_m: Option<f64>,
    t_ta_s: Option<f64>,
    earth: &str,
) -> PyResult<Bound<'py, PyList>> {
    let earth = match earth {
        "daidalus" => Ellipsoid::DAIDALUS_SPHERE,
        "wgs84" => Ellipsoid::WGS84,
        other => {
            return Err(bad_input(format!(
                "earth: {other:?} is neither \"daidalus\" nor \"wgs84\""
            )));
        }
    };
    let pick = |name: &str, given: Option<f64>, default: f64, max: f64, unit: &str| match given {
        Some(v) if !(v.is_finite() && (0.0..=max).contains(&v)) => Err(bad_input(format!(
            "{name}: must be a number within [0, {max}] {unit}, got {v}"
        ))),
        Some(v) => Ok(v),
        None => Ok(default),
    };
    let thresholds = |p: &cacn::Params| -> PyResult<AlertThresholds> {
        Ok(AlertThresholds {
            t_ta_s: pick("t_ta_s", t_ta_s, p.t_ta_s, MAX_HORIZON_S, "s")?,
            dmod_m: pick("dmod_m", dmod_m, p.dmod_m, MAX_DISTANCE_M, "m")?,
            zthr_m: pick("zthr_m", zthr_m, p.zthr_m, MAX_DISTANCE_M, "m")?,
        })
    };
    let daa_path = source.extract::<PathBuf>().ok().filter(|p| is_daa(p));
    let mut rows = Vec::new();
    let mut push = |row: DetectRow| -> std::io::Result<()> {
        rows.push(row);
        Ok(())
    };
    if let Some(path) = daa_path {
        let th = thresholds(&cacn::Params::default())?;
        let file = path.display().to_string();
        let trace = py.detach(|| load_daa(&path)).map_err(|e| {
            located(
                py,
                format!("{file}: {e}"),
                &file,
                &[(String::new(), e.line, None, e.kind.to_string())],
            )
        })?;
        py.detach(|| each_daa_row(&trace, &th, earth, &mut push))
            .map_err(|e| bad_input(e.to_string()))?;
    } else {
        let scenario = scenario_arg(py, source)?.scenario;
        scenario_table_budget(&scenario).map_err(|m| {
            scenario_error(
                py,
                &cacn::scenario::ScenarioError::single(
                    scenario.display_name(),
                    cacn::scenario::Problem::new("", m),
                ),
            )
        })?;
        let th = thresholds(&scenario.params)?;
        py.detach(|| each_scenario_row(&scenario, &th, &mut push))
            .map_err(|e| bad_input(e.to_string()))?;
    }
    let out = PyList::empty(py);
    for r in rows {
        let d = PyDict::new(py);
        d.set_item("t", r.t)?;
        d.set_item("a", r.a)?;
        d.set_item("b", r.b)?;
        d.set_item("range_h_m", r.range_h_m)?;
        d.set_item("range_z_m", r.range_z_m)?;
        d.set_item("closure_h_mps", r.closure_h_mps)?;
        d.set_item("closure_z_mps", r.closure_z_mps)?;
        d.set_item("tcpa_s", r.tcpa_s)?;
        d.set_item("dcpa_m", r.dcpa_m)?;
        d.set_item("tau_mod_s", r.tau_mod_s)?;
        d.set_item("tcoa_s", r.tcoa_s)?;
        d.set_item("ta", r.ta)?;
        out.append(d)?;
    }
    Ok(out)
}

/// Whether `path` names a `.daa` trace (by extension, any case), as `cacn detect` decides.
fn is_daa(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("daa"))
}
