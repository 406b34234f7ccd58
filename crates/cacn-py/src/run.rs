//! `cacn.run` and its result, `cacn.Run`.

use std::path::PathBuf;

use cacn::output::{Provenance, TRAJECTORY_HEADER, event_json, summary_json, track_deg};
use cacn::params::{CnOptions, CnSwitches};
use cacn::resolve::resolver_by_name;
use cacn::sim::RunResult;
use numpy::PyArray1;
use pyo3::exceptions::PyImportError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::to_py;
use crate::errors::{CacnError, bad_input, scenario_error};
use crate::picture::PyResolver;
use crate::scenario::{PyScenario, load};

/// The result of one run: its summary, events and trajectories.
#[pyclass(module = "cacn", frozen, name = "Run")]
pub struct PyRun {
    run: RunResult,
    provenance: Provenance,
}

#[pymethods]
impl PyRun {
    /// The dict of `summary.json`: the metrics, the seed, the scenario's hash and every
    /// parameter in force.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = summary_json(&self.run, &self.provenance)
            .map_err(|e| CacnError::new_err(e.to_string()))?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| CacnError::new_err(e.to_string()))?;
        to_py(py, &value)
    }

    /// The events of `events.jsonl`, one dict each, in time order.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for e in &self.run.events {
            list.append(to_py(py, &event_json(&self.run, e))?)?;
        }
        Ok(list)
    }

    /// The columns of `trajectories.csv` as numpy arrays (one row per UAV per step): numbers
    /// as float64 (`approaching_time_s` NaN where the CSV cell is empty), `key_node` as bool,
    /// `id`, `mode` and `sense` as str (`sense` empty without a command).
    #[getter]
    fn trajectories<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows = &self.run.rows;
        let d = PyDict::new(py);
        let numbers = |f: &dyn Fn(&cacn::sim::TrajectoryRow) -> f64| -> Vec<f64> {
            rows.iter().map(f).collect()
        };
        let strings =
            |f: &dyn Fn(&cacn::sim::TrajectoryRow) -> String| -> PyResult<Bound<'py, PyAny>> {
                let list: Vec<String> = rows.iter().map(f).collect();
                py.import("numpy")?.call_method1("array", (list, "U"))
            };
        for column in TRAJECTORY_HEADER.split(',') {
            let value: Bound<'py, PyAny> = match column {
                "t" => PyArray1::from_vec(py, numbers(&|r| r.t)).into_any(),
                "id" => strings(&|r| self.run.ids[r.uav].clone())?,
                "x" => PyArray1::from_vec(py, numbers(&|r| r.pos.x)).into_any(),
                "y" => PyArray1::from_vec(py, numbers(&|r| r.pos.y)).into_any(),
                "z" => PyArray1::from_vec(py, numbers(&|r| r.pos.z)).into_any(),
                "vx" => PyArray1::from_vec(py, numbers(&|r| r.vel.x)).into_any(),
                "vy" => PyArray1::from_vec(py, numbers(&|r| r.vel.y)).into_any(),
                "vz" => PyArray1::from_vec(py, numbers(&|r| r.vel.z)).into_any(),
                "pitch" => PyArray1::from_vec(py, numbers(&|r| r.pitch)).into_any(),
                "mode" => strings(&|r| r.mode.as_str().to_string())?,
                "track_deg" => {
                    PyArray1::from_vec(py, numbers(&|r| track_deg(r.heading))).into_any()
                }
                "sense" => strings(&|r| r.sense.map_or("", |s| s.as_str()).to_string())?,
                "strength" => PyArray1::from_vec(py, numbers(&|r| r.strength)).into_any(),
                "approaching_time_s" => {
                    PyArray1::from_vec(py, numbers(&|r| r.approaching_time_s.unwrap_or(f64::NAN)))
                        .into_any()
                }
                "time_cost_s" => PyArray1::from_vec(py, numbers(&|r| r.time_cost_s)).into_any(),
                "key_node" => {
                    PyArray1::from_vec(py, rows.iter().map(|r| r.key_node).collect::<Vec<bool>>())
                        .into_any()
                }
                other => {
                    return Err(CacnError::new_err(format!(
                        "trajectories.csv column {other:?} has no array (a library update the \
                         package does not know)"
                    )));
                }
            };
            d.set_item(column, value)?;
        }
        Ok(d)
    }

    /// The UAV ids, in the order the run flew and lists them.
    #[getter]
    fn ids(&self) -> Vec<String> {
        self.run.ids.clone()
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> String {
        self.run.method.clone()
    }

    /// The trajectories as a pandas DataFrame (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|_| {
            PyImportError::new_err("Run.to_pandas needs pandas: pip install pandas")
        })?;
        pandas.call_method1("DataFrame", (self.trajectories(py)?,))
    }

    /// Writes the run's data files into folder `out` as `cacn run --no-html` does
    /// (`summary.json`, `trajectories.csv`, `events.jsonl`, `edges.csv`, `network.json`),
    /// whole or not at all; a folder holding other files is refused unless `force`. Returns
    /// the paths written.
    #[pyo3(signature = (out, force = false))]
    fn write(&self, py: Python<'_>, out: PathBuf, force: bool) -> PyResult<Vec<PathBuf>> {
        py.detach(|| {
            let folder = cacn::atomic::RunFolder::prepare(&out, force).map_err(|e| match e {
                cacn::atomic::FolderError::Io { .. } => format!("cannot write {e}"),
                _ => format!("out: {e}"),
            })?;
            let written = cacn::output::write_run_files(&self.run, folder.path(), &self.provenance)
                .map_err(|e| format!("cannot write {}: {e}", out.display()))?;
            folder.commit(&written).map_err(|e| e.to_string())
        })
        .map_err(CacnError::new_err)
    }

    fn __repr__(&self) -> String {
        let s = &self.run.summary;
        format!(
            "<cacn.Run {:?} with {}: {}/{} arrived, {} losses of separation>",
            s.scenario, s.method, s.arrived, s.uav_count, s.los_events
        )
    }
}

/// The CN switches given as keywords, applied to `base` as the CLI's flags are (the library's
/// `CnSwitches`): `preset` first (`"paper"` or `"default"`), then each switch.
pub fn switches(base: CnOptions, kw: Option<&Bound<'_, PyDict>>) -> PyResult<CnOptions> {
    let Some(kw) = kw else {
        return Ok(base);
    };
    let mut given = CnSwitches::default();
    if let Some(p) = kw.get_item("preset")? {
        let p: String = p.extract()?;
        given.set("preset", &p).map_err(bad_input)?;
    }
    for (k, v) in kw.iter() {
        let key: String = k.extract()?;
        if key == "preset" {
            continue;
        }
        CnSwitches::check_name(&key).map_err(bad_input)?;
        let value: String = v
            .extract()
            .map_err(|_| bad_input(format!("{key}: expected a string")))?;
        given.set(&key, &value).map_err(bad_input)?;
    }
    let mut o = base;
    given.apply(&mut o);
    Ok(o)
}

/// A scenario argument: a `cacn.Scenario`, or the path of a file to load.
pub fn scenario_arg(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<PyScenario> {
    if let Ok(s) = obj.cast::<PyScenario>() {
        return Ok(s.get().clone());
    }
    let path: PathBuf = obj.extract().map_err(|_| {
        bad_input("scenario: expected a cacn.Scenario or the path of a scenario file")
    })?;
    load(py, path)
}

/// Flies a scenario (a `cacn.Scenario` or a path) with a built-in `method` or with
/// `resolver`, an object with `resolve(picture) -> commands`; `seed` replaces the scenario's
/// `params.seed`; the keywords are the CN switches (`preset`, `collision_space`, `loop`,
/// `sense_rule`, `target`, `rate`). The simulation runs without the GIL unless the resolver
/// is Python, which takes it at each decision.
#[pyfunction]
#[pyo3(signature = (scenario, method = "contraction", seed = None, resolver = None, **switches))]
pub fn run(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    method: &str,
    seed: Option<u64>,
    resolver: Option<&Bound<'_, PyAny>>,
    switches: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyRun> {
    let PyScenario {
        mut scenario,
        provenance,
    } = scenario_arg(py, scenario)?;
    scenario.params.cn = self::switches(scenario.params.cn, switches)?;
    if let Some(seed) = seed {
        scenario.params.seed = seed;
    }
    scenario.run_budget().map_err(|p| {
        scenario_error(
            py,
            &cacn::scenario::ScenarioError::single(scenario.display_name(), p),
        )
    })?;
    let run = match resolver {
        Some(object) => {
            let mut resolver = PyResolver::new(object)?;
            resolver.for_scenario(&scenario);
            let run = py.detach(|| cacn::sim::run(&scenario, &mut resolver));
            if let Some(e) = resolver.take_error() {
                return Err(e);
            }
            run
        }
        None => py
            .detach(|| {
                resolver_by_name(method, scenario.params.seed)
                    .map(|mut resolver| cacn::sim::run(&scenario, resolver.as_mut()))
            })
            .map_err(|e| bad_input(format!("method: {e}")))?,
    };
    Ok(PyRun { run, provenance })
}
