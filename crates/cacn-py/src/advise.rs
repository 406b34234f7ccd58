//! `cacn.Advisor`: one decision of a resolution method over a picture a host builds, for hosts
//! other than the simulator (BlueSky's plugin, a live feed): tracks in, commands out
//! ([`cacn::step::decide`]).

use cacn::network::BroadPhase;
use cacn::picture::{Command, Intent, Mode, Picture, Route, Track, TrackId};
use cacn::resolve::{Resolver, resolver_by_name};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{overlay_params, to_py};
use crate::errors::{bad_input, scenario_error};
use crate::picture::{PyCommand, lib_command};

/// A resolution method kept from one decision to the next (resolvers remember the encounters
/// in progress by track index: give the tracks in the same order every time).
#[pyclass(module = "cacn", unsendable, name = "Advisor")]
pub struct PyAdvisor {
    resolver: Box<dyn Resolver>,
    params: cacn::Params,
}

/// What one decision says.
#[pyclass(module = "cacn", frozen, get_all, name = "Advice")]
pub struct PyAdvice {
    /// The vertical command of each track commanded in this decision, `(index, command)`, in
    /// the order first issued (the last command of a track wins).
    pub commands: Py<PyList>,
    /// The tracks told to go back to their route level.
    pub returns: Py<PyList>,
    /// The key nodes chosen (CN methods).
    pub key_nodes: Py<PyList>,
    /// The pairs in traffic alert.
    pub alerts: Py<PyList>,
}

#[pymethods]
impl PyAdvisor {
    /// A built-in `method` (`cacn.methods()`) seeded with `seed`, with the parameters given
    /// (keys of a scenario's `[params]`, checked as in a scenario file).
    #[new]
    #[pyo3(signature = (method = "contraction", seed = 1, **params))]
    fn new(
        py: Python<'_>,
        method: &str,
        seed: u64,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let resolver =
            resolver_by_name(method, seed).map_err(|e| bad_input(format!("method: {e}")))?;
        let mut value = serde_json::to_value(cacn::Params::default())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        overlay_params(&mut value, params)?;
        let origin = "Advisor parameters";
        let mut params: cacn::Params = serde_json::from_value(value).map_err(|e| {
            scenario_error(
                py,
                &cacn::scenario::ScenarioError::single(
                    origin,
                    cacn::scenario::Problem::new("params", e.to_string()),
                ),
            )
        })?;
        params.seed = seed;
        // The parameters' own checks (ranges, finiteness), without the UAVs a scenario has.
        let problems: Vec<_> = cacn::Scenario {
            params: params.clone(),
            ..Default::default()
        }
        .validate()
        .into_iter()
        .filter(|p| p.field.starts_with("params"))
        .collect();
        if !problems.is_empty() {
            return Err(scenario_error(
                py,
                &cacn::scenario::ScenarioError {
                    file: origin.into(),
                    problems,
                },
            ));
        }
        Ok(Self { resolver, params })
    }

    /// The method's name.
    #[getter]
    fn method(&self) -> String {
        self.resolver.name().to_string()
    }

    /// Every parameter in force.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let value =
            serde_json::to_value(&self.params).map_err(|e| PyValueError::new_err(e.to_string()))?;
        to_py(py, &value)
    }

    /// One decision at time `t` (s) over `tracks`, each a dict: `pos` and `vel` (local
    /// east-north-up, m and m/s), and optionally `route` (`(start, goal)`: the leg whose
    /// altitude is the route level; default straight ahead at the present level), `mode`
    /// (`"cruise"`, `"avoid"`, `"return"`), `command` (the `VerticalCommand` in force or last
    /// in force) and `cooperative` (default true).
    fn decide(&mut self, py: Python<'_>, t: f64, tracks: &Bound<'_, PyAny>) -> PyResult<PyAdvice> {
        if !t.is_finite() {
            return Err(bad_input(format!("t: {t} is not a finite time (s)")));
        }
        let params = &self.params;
        let mut picture = Picture::new(t);
        for (i, item) in tracks.try_iter()?.enumerate() {
            let item = item?;
            let d = item
                .cast::<PyDict>()
                .map_err(|_| PyTypeError::new_err(format!("tracks[{i}]: expected a dict")))?;
            picture.push(track(i, d, t, params)?);
        }
        // The steps of cacn::step::decide, keeping the alerts the decision was made on.
        let mut network = cacn::step::detect(&picture, params, BroadPhase::Grid);
        let alerted: Vec<(usize, usize)> = network.alerts.iter().copied().collect();
        let resolver = self.resolver.as_mut();
        let mut decision = cacn::step::resolve(&mut picture, &mut network, params, resolver);
        cacn::step::returns(&mut picture, &mut network, params, &mut decision);
        let commands = PyList::empty(py);
        let mut last: Vec<(usize, PyCommand)> = Vec::new();
        let mut returns = Vec::new();
        for (k, cmd) in &decision.commands {
            match cmd {
                Command::Vertical(c) => {
                    let c = PyCommand::from_lib(c);
                    match last.iter_mut().find(|(j, _)| j == k) {
                        Some(slot) => slot.1 = c,
                        None => last.push((*k, c)),
                    }
                }
                Command::Return => returns.push(*k),
                Command::Track { .. } => {}
            }
        }
        for (k, c) in last {
            commands.append((k, Py::new(py, c)?))?;
        }
        let alerts = PyList::empty(py);
        for (i, j) in alerted {
            alerts.append((i, j))?;
        }
        Ok(PyAdvice {
            commands: commands.unbind(),
            returns: PyList::new(py, returns)?.unbind(),
            key_nodes: PyList::new(py, &decision.key_nodes)?.unbind(),
            alerts: alerts.unbind(),
        })
    }
}

/// A track of the host's picture.
fn track(i: usize, d: &Bound<'_, PyDict>, t: f64, params: &cacn::Params) -> PyResult<Track> {
    let vector = |key: &str| -> PyResult<cacn::math::Vec3> {
        let v = d
            .get_item(key)?
            .ok_or_else(|| bad_input(format!("tracks[{i}]: needs {key:?}")))?;
        let (x, y, z): (f64, f64, f64) = v
            .extract()
            .map_err(|_| bad_input(format!("tracks[{i}].{key}: expected three numbers")))?;
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(bad_input(format!("tracks[{i}].{key}: not finite")));
        }
        Ok(cacn::math::Vec3::new(x, y, z))
    };
    let pos = vector("pos")?;
    let vel = vector("vel")?;
    let id = TrackId(u32::try_from(i).map_err(|_| bad_input("too many tracks"))?);
    let mut track = Track::new(id, pos, vel);
    let route = match d.get_item("route")? {
        None => None,
        Some(r) if r.is_none() => None,
        Some(r) => {
            let (a, b): ((f64, f64, f64), (f64, f64, f64)) = r.extract().map_err(|_| {
                bad_input(format!("tracks[{i}].route: expected (start, goal) points"))
            })?;
            Some(Route {
                start: cacn::math::Vec3::new(a.0, a.1, a.2),
                goal: cacn::math::Vec3::new(b.0, b.1, b.2),
            })
        }
    };
    let mode = match d.get_item("mode")? {
        None => Mode::Cruise,
        Some(m) => match m.extract::<String>()?.as_str() {
            "cruise" => Mode::Cruise,
            "avoid" => Mode::Avoid,
            "return" => Mode::Return,
            other => {
                return Err(bad_input(format!(
                    "tracks[{i}].mode: {other:?} is not \"cruise\", \"avoid\" or \"return\""
                )));
            }
        },
    };
    let command = match d.get_item("command")? {
        None => None,
        Some(c) if c.is_none() => None,
        Some(c) => {
            let c = c.cast::<PyCommand>().map_err(|_| {
                PyTypeError::new_err(format!(
                    "tracks[{i}].command: expected a cacn.VerticalCommand"
                ))
            })?;
            Some(lib_command(
                c.get(),
                t,
                vel.length() * params.pitch_max_rad.sin(),
            )?)
        }
    };
    if route.is_some() || mode != Mode::Cruise || command.is_some() {
        let route = route.unwrap_or(Route {
            start: pos,
            goal: pos + cacn::math::Vec3::new(vel.x, vel.y, 0.0) * 3600.0,
        });
        let intent = match (mode, command) {
            (Mode::Avoid, Some(c)) => Intent::avoiding(route, c),
            (Mode::Return, Some(c)) => Intent::returning(route, c),
            (Mode::Avoid | Mode::Return, None) => {
                return Err(bad_input(format!(
                    "tracks[{i}]: mode {:?} needs the command in force",
                    mode.as_str()
                )));
            }
            _ => Intent::cruise(route),
        };
        track = track.with_intent(intent);
    }
    if let Some(c) = d.get_item("cooperative")?
        && !c.extract::<bool>()?
    {
        track = track.non_cooperative();
    }
    Ok(track)
}
