//! Python values as the scene-file values `Scene[key] = value` and sweeps
//! set: written as TOML, so they are read exactly as a file's are.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// `value` written as a TOML value: `True` → `true`, `16` → `16`,
/// `0.5` → `0.5`, `"phong"` → `"phong"`, lists and tuples → arrays, dicts →
/// inline tables.
#[pyfunction]
pub fn toml_value(value: &Bound<'_, PyAny>) -> PyResult<String> {
    if value.is_instance_of::<PyBool>() {
        return Ok(if value.extract::<bool>()? { "true" } else { "false" }.to_string());
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(value.str()?.to_string());
    }
    if value.is_instance_of::<PyFloat>() {
        let v: f64 = value.extract()?;
        return Ok(if v.is_nan() {
            "nan".into()
        } else if v.is_infinite() {
            if v > 0.0 { "inf".into() } else { "-inf".into() }
        } else {
            format!("{v:?}")
        });
    }
    if value.is_instance_of::<PyString>() {
        let s: String = value.extract()?;
        return serde_json::to_string(&s).map_err(|e| PyTypeError::new_err(e.to_string()));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut items = Vec::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| PyTypeError::new_err("scene table keys must be strings"))?;
            items.push(format!("{} = {}", serde_json::to_string(&key).unwrap_or_default(), toml_value(&v)?));
        }
        return Ok(format!("{{ {} }}", items.join(", ")));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() || value.hasattr("tolist")? {
        let items = if value.hasattr("tolist")? { value.call_method0("tolist")? } else { value.clone() };
        if !(items.is_instance_of::<PyList>() || items.is_instance_of::<PyTuple>()) {
            return toml_value(&items);
        }
        let parts: PyResult<Vec<String>> = items.try_iter()?.map(|v| toml_value(&v?)).collect();
        return Ok(format!("[{}]", parts?.join(", ")));
    }
    Err(PyTypeError::new_err(format!(
        "a scene value is a bool, number, string, list or dict, not {}",
        value.get_type().name()?
    )))
}
