//! `cacn.Scenario`, `cacn.load`, `cacn.loads` and `cacn.generate`.

use std::path::PathBuf;

use cacn::generate::{Family, Generator, OptionKind, OptionValue, option_kind};
use cacn::output::Provenance;
use cacn::scenario::{Format, Problem, ScenarioError as LibScenarioError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{overlay_params, to_py, vec3};
use crate::errors::{CacnError, bad_input, scenario_error};

/// A scenario: the UAVs of a run, their routes and the parameters (immutable; `with_params`
/// gives a changed copy).
#[pyclass(module = "cacn", frozen, name = "Scenario")]
#[derive(Clone)]
pub struct PyScenario {
    pub scenario: cacn::Scenario,
    /// The SHA-256 of the bytes it was read from (of its TOML text when built in memory),
    /// written into `summary.json` as the CLI writes it.
    pub provenance: Provenance,
}

impl PyScenario {
    /// A scenario built in memory: its provenance is the hash of its TOML text.
    pub fn built(py: Python<'_>, scenario: cacn::Scenario) -> PyResult<Self> {
        let text = cacn::scenario::to_toml_string(&scenario).map_err(|e| scenario_error(py, &e))?;
        Ok(Self {
            provenance: Provenance::of_bytes(text.as_bytes()),
            scenario,
        })
    }
}

#[pymethods]
impl PyScenario {
    /// The scenario's name (`None` when it has none).
    #[getter]
    fn name(&self) -> Option<String> {
        self.scenario.name.clone()
    }

    /// The UAVs in file order: dicts with `id`, `start` and `goal` (x, y, z metres, local
    /// east-north-up) and `speed_mps` (`None`: the `params` speed).
    #[getter]
    fn uavs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for u in &self.scenario.uavs {
            let d = PyDict::new(py);
            d.set_item("id", &u.id)?;
            d.set_item("start", vec3(py, u.start)?)?;
            d.set_item("goal", vec3(py, u.goal)?)?;
            d.set_item("speed_mps", u.speed_mps)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// Every parameter in force, as the keys of a scenario's `[params]` table.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let value = serde_json::to_value(&self.scenario.params)
            .map_err(|e| CacnError::new_err(e.to_string()))?;
        to_py(py, &value)
    }

    /// The geographic origin of the local frame as a dict (`lat_deg`, `lon_deg`, `alt_m`), or
    /// `None` for a purely local scenario.
    #[getter]
    fn origin<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self.scenario.origin {
            None => Ok(py.None().into_bound(py)),
            Some(o) => {
                let d = PyDict::new(py);
                d.set_item("lat_deg", o.lat_deg)?;
                d.set_item("lon_deg", o.lon_deg)?;
                d.set_item("alt_m", o.alt_m)?;
                Ok(d.into_any())
            }
        }
    }

    /// The scenario as a TOML document (every parameter written out); `cacn.loads` reads it
    /// back as this scenario.
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        cacn::scenario::to_toml_string(&self.scenario).map_err(|e| scenario_error(py, &e))
    }

    /// The scenario as JSON.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        cacn::scenario::to_json_string(&self.scenario).map_err(|e| scenario_error(py, &e))
    }

    /// What the scenario holds, for people (what `cacn validate` prints).
    fn describe(&self) -> String {
        cacn::scenario::describe(&self.scenario)
    }

    /// A copy with the parameters given changed (keys of `[params]`, e.g. `separation_m=50`,
    /// `cn={"loop": "one-per-space"}`); checked as a scenario file is.
    ///
    /// Raises `cacn.ScenarioError` naming the parameter.
    #[pyo3(signature = (**params))]
    fn with_params(&self, py: Python<'_>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut value = serde_json::to_value(&self.scenario.params)
            .map_err(|e| CacnError::new_err(e.to_string()))?;
        let origin = format!("{} (with_params)", self.scenario.display_name());
        overlay_params(&mut value, params)?;
        let params: cacn::Params = serde_json::from_value(value).map_err(|e| {
            scenario_error(
                py,
                &LibScenarioError::single(&origin, Problem::new("params", e.to_string())),
            )
        })?;
        let mut scenario = self.scenario.clone();
        scenario.params = params;
        let problems = scenario.validate();
        if !problems.is_empty() {
            return Err(scenario_error(
                py,
                &LibScenarioError {
                    file: origin,
                    problems,
                },
            ));
        }
        Self::built(py, scenario)
    }

    fn __len__(&self) -> usize {
        self.scenario.uavs.len()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyScenario>()
            .is_ok_and(|o| o.get().scenario == self.scenario)
    }

    fn __repr__(&self) -> String {
        format!(
            "<cacn.Scenario {:?}: {} UAVs>",
            self.scenario.display_name(),
            self.scenario.uavs.len()
        )
    }
}

/// Reads, parses and validates a scenario file: TOML, JSON, or a BlueSky `.scn`, chosen by the
/// extension. Raises `cacn.ScenarioError` with the file, line and column of each problem.
#[pyfunction]
pub fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyScenario> {
    let (scenario, bytes) =
        cacn::scenario::load_with_bytes(&path).map_err(|e| scenario_error(py, &e))?;
    Ok(PyScenario {
        scenario,
        provenance: Provenance::of_bytes(&bytes),
    })
}

/// Parses a scenario held in a string: `format` is `"toml"`, `"json"` or `"scn"` (BlueSky);
/// `name` names it in errors.
#[pyfunction]
#[pyo3(signature = (text, format = "toml", name = "<string>"))]
pub fn loads(py: Python<'_>, text: &str, format: &str, name: &str) -> PyResult<PyScenario> {
    let format = match format.to_ascii_lowercase().as_str() {
        "toml" => Format::Toml,
        "json" => Format::Json,
        "scn" | "bluesky" => Format::BlueSky,
        other => {
            return Err(bad_input(format!(
                "format: {other:?} is not one of \"toml\", \"json\", \"scn\""
            )));
        }
    };
    let scenario =
        cacn::scenario::parse_str(text, format, name).map_err(|e| scenario_error(py, &e))?;
    Ok(PyScenario {
        scenario,
        provenance: Provenance::of_bytes(text.as_bytes()),
    })
}

/// A scenario of a standard family (`cacn generate`): `n` UAVs where the family has a count,
/// `seed` (params.seed, and the draw of the random families), and the family's options by
/// the CLI's names with `_` for `-` (`distance_m`, `angle_deg`, `band_m=(500, 800)`,
/// `goal_jitter_deg`, `density`…). An option the family does not take is an error. The rules
/// are the library's (`Generator::with_options`), shared with `cacn generate`.
#[pyfunction]
#[pyo3(signature = (family, n = None, seed = None, **options))]
pub fn generate(
    py: Python<'_>,
    family: &str,
    n: Option<usize>,
    seed: Option<u64>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyScenario> {
    let family: Family = family.parse().map_err(bad_input)?;
    let mut given: Vec<(String, OptionValue)> = Vec::new();
    if let Some(n) = n {
        given.push(("n".to_owned(), OptionValue::Count(n)));
    }
    if let Some(options) = options {
        for (k, v) in options.iter() {
            let key: String = k.extract()?;
            let value = match option_kind(&key) {
                Some(OptionKind::Band) => {
                    let (lo, hi): (f64, f64) = v.extract().map_err(|_| {
                        bad_input(format!("{key}: expected a pair (LOW, HIGH) of numbers (m)"))
                    })?;
                    OptionValue::Band(lo, hi)
                }
                Some(OptionKind::Count) => OptionValue::Count(
                    v.extract()
                        .map_err(|_| bad_input(format!("{key}: expected a whole number ≥ 0")))?,
                ),
                _ => OptionValue::Number(
                    v.extract()
                        .map_err(|_| bad_input(format!("{key}: expected a number")))?,
                ),
            };
            given.push((key, value));
        }
    }
    let given: Vec<(&str, OptionValue)> = given.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    let scenario = Generator::with_options(family, &given)
        .and_then(|g| g.generate(seed.unwrap_or(1)))
        .map_err(|e| bad_input(e.message(|name| name.replace('-', "_"))))?;
    PyScenario::built(py, scenario)
}
