//! Values between the library and Python: JSON values (summary.json, events.jsonl, params) as
//! Python dicts, lists and scalars, and back.

use pyo3::IntoPyObjectExt;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;

/// A JSON value as the Python object `json.loads` would give.
pub fn to_py<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    match value {
        Value::Null => Ok(py.None().into_bound(py)),
        Value::Bool(b) => b.into_bound_py_any(py),
        Value::Number(n) => {
            if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)
            } else if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)
            }
        }
        Value::String(s) => s.into_bound_py_any(py),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_py(py, item)?)?;
            }
            Ok(list.into_any())
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_py(py, v)?)?;
            }
            Ok(dict.into_any())
        }
    }
}

/// A Python object of JSON's kinds (dict with string keys, list or tuple, str, int, float,
/// bool, None) as a JSON value; `what` names it in the error.
pub fn from_py(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Value> {
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(u) = obj.extract::<u64>() {
            return Ok(Value::from(u));
        }
        return Ok(Value::from(obj.extract::<i64>()?));
    }
    if obj.is_instance_of::<PyFloat>() {
        let x: f64 = obj.extract()?;
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| PyValueError::new_err(format!("{what}: {x} is not a finite number")));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(Value::String(obj.extract()?));
    }
    if let Ok(dict) = obj.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in dict.iter() {
            let key: String = k
                .extract()
                .map_err(|_| PyValueError::new_err(format!("{what}: keys must be strings")))?;
            let value = from_py(&v, &format!("{what}.{key}"))?;
            map.insert(key, value);
        }
        return Ok(Value::Object(map));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in obj.try_iter()?.enumerate() {
            items.push(from_py(&item?, &format!("{what}[{i}]"))?);
        }
        return Ok(Value::Array(items));
    }
    // numpy scalars and other numbers.
    if let Ok(x) = obj.extract::<f64>() {
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| PyValueError::new_err(format!("{what}: {x} is not a finite number")));
    }
    Err(PyValueError::new_err(format!(
        "{what}: a {} is not a value of a scenario file",
        obj.get_type().name()?
    )))
}

/// A vector as a tuple `(x, y, z)`.
pub fn vec3<'py>(py: Python<'py>, v: cacn::math::Vec3) -> PyResult<Bound<'py, PyTuple>> {
    PyTuple::new(py, [v.x, v.y, v.z])
}

/// Keyword parameters laid over parameters as JSON (`value`, the `[params]` table): a key
/// holding a table (`cn={...}`) updates that table key by key, any other key is replaced.
/// The caller deserialises and validates the result, as a scenario file's `[params]` is.
pub fn overlay_params(
    value: &mut serde_json::Value,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    let Some(params) = params else {
        return Ok(());
    };
    for (k, v) in params.iter() {
        let key: String = k.extract()?;
        let given = from_py(&v, &format!("params.{key}"))?;
        match (value.get_mut(&key), given) {
            (Some(serde_json::Value::Object(old)), serde_json::Value::Object(new)) => {
                old.extend(new);
            }
            (_, given) => value[&key] = given,
        }
    }
    Ok(())
}
