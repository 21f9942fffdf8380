//! `rotorpath.Scenario`: a validated scenario, read from TOML text, a file or a dict (through
//! TOML, so a dict's errors name the same keys a file's do), written back as TOML or a dict.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use rotorpath_core::scenario::SHIPPED;

use crate::guard::unwinding;

pyo3::create_exception!(
    rotorpath,
    ScenarioError,
    PyValueError,
    "A scenario is invalid: `.key` is the dotted key path (e.g. `gains.k1`, or None where the \
     text could not be read at all) and `.message` what is wrong with it."
);

/// The core's error as a Python `ScenarioError` with `.key` and `.message` set.
pub fn scenario_error(py: Python<'_>, e: &rotorpath_core::ScenarioError) -> PyErr {
    let key = e.key().map(str::to_string);
    let message = match e {
        rotorpath_core::ScenarioError::Parse { message, .. } => message.clone(),
        rotorpath_core::ScenarioError::Invalid { message, .. } => message.clone(),
    };
    let err = ScenarioError::new_err(e.to_string());
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail short of memory exhaustion;
    // if it did, the exception still carries its text.
    let _ = value.setattr("key", key);
    let _ = value.setattr("message", message);
    err
}

/// A scenario: vehicle, controller, gains, path, start, clock, integrator (the TOML file's
/// tables). Build one with `Scenario.from_toml`, `Scenario.from_file`, `Scenario.from_dict`
/// or `Scenario.shipped`; every constructor validates and raises `ScenarioError`.
#[pyclass(name = "Scenario", module = "rotorpath", frozen)]
#[derive(Clone, Debug)]
pub struct Scenario {
    pub inner: rotorpath_core::Scenario,
}

impl Scenario {
    fn parse(py: Python<'_>, text: &str) -> PyResult<Self> {
        match unwinding("Scenario.from_toml", || {
            rotorpath_core::Scenario::from_toml_str(text)
        })? {
            Ok(inner) => Ok(Scenario { inner }),
            Err(e) => Err(scenario_error(py, &e)),
        }
    }
}

#[pymethods]
impl Scenario {
    /// Parse and validate the text of a scenario file.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        Self::parse(py, text)
    }

    /// Read and validate a scenario file (`OSError` if it cannot be read).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("{}: cannot read: {e}", path.display()))
        })?;
        Self::parse(py, &text).inspect_err(|e| {
            if e.is_instance_of::<ScenarioError>(py) {
                // Name the file, keep `.key` and `.message`.
                let value = e.value(py);
                let text = format!("{}: {}", path.display(), value);
                let _ = value.setattr("args", (text,));
            }
        })
    }

    /// A scenario from a dict shaped like the TOML file (`{"name": ..., "vehicle": {"mass":
    /// 4.76}, ...}`). Keys whose value is None are left out (the file's default). Converted
    /// to TOML and read as a file is, so errors name the same keys.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let table = table_of(d, "")?;
        let text = toml::to_string(&table)
            .map_err(|e| PyValueError::new_err(format!("cannot write the dict as TOML: {e}")))?;
        Self::parse(py, &text)
    }

    /// One of the scenarios built into the core (the files in `assets/scenarios/`), by stem:
    /// `paper`, `lee-case1`, `circle`, ... (`Scenario.shipped_names()` lists them).
    #[staticmethod]
    fn shipped(py: Python<'_>, name: &str) -> PyResult<Self> {
        let Some((_, text)) = SHIPPED.iter().find(|(n, _)| *n == name) else {
            return Err(PyValueError::new_err(format!(
                "no shipped scenario `{name}` (there are: {})",
                Self::shipped_names().join(", ")
            )));
        };
        Self::parse(py, text)
    }

    /// The stems `Scenario.shipped` knows.
    #[staticmethod]
    fn shipped_names() -> Vec<&'static str> {
        SHIPPED.iter().map(|(n, _)| *n).collect()
    }

    /// The scenario as TOML text (what `from_toml` reads back to an equal scenario).
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        self.inner
            .to_toml_string()
            .map_err(|e| scenario_error(py, &e))
    }

    /// The scenario as a dict (the TOML file's tables; `from_dict` reads it back).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.to_toml(py)?;
        let table: toml::Table = toml::from_str(&text)
            .map_err(|e| PyValueError::new_err(format!("cannot read back the TOML: {e}")))?;
        to_python(py, &toml::Value::Table(table))
    }

    /// The scenario's `name`.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Which controller flies it: `"paper"` or `"lee"`.
    #[getter]
    fn controller(&self) -> &'static str {
        match self.inner.controller.kind {
            rotorpath_core::control::ControllerKind::Paper => "paper",
            rotorpath_core::control::ControllerKind::Lee => "lee",
        }
    }

    /// Simulated time, s.
    #[getter]
    fn duration_secs(&self) -> f64 {
        self.inner.duration_secs
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Scenario>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, controller={:?}, path={:?}, duration_secs={})",
            self.inner.name,
            self.controller(),
            self.inner.path.kind(),
            self.inner.duration_secs
        )
    }
}

/// The dotted key of `key` below `prefix`.
fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

fn table_of(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "{}: scenario keys must be strings (got {})",
                if prefix.is_empty() {
                    "(top level)"
                } else {
                    prefix
                },
                k.repr().map(|r| r.to_string()).unwrap_or_default()
            ))
        })?;
        if v.is_none() {
            continue;
        }
        let path = join(prefix, &key);
        table.insert(key, value_of(&v, &path)?);
    }
    Ok(table)
}

/// A Python value as TOML: bool, int, float, str, list/tuple (and anything with `tolist()`,
/// such as a numpy array or scalar), dict.
fn value_of(v: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v.extract().map_err(|_| {
            PyValueError::new_err(format!("{path}: integer out of range for a scenario"))
        })?;
        return Ok(toml::Value::Integer(i));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(toml::Value::Table(table_of(d, path)?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            items.push(value_of(&item?, &format!("{path}[{i}]"))?);
        }
        return Ok(toml::Value::Array(items));
    }
    if v.hasattr("tolist")? {
        return value_of(&v.call_method0("tolist")?, path);
    }
    Err(PyTypeError::new_err(format!(
        "{path}: cannot be written to a scenario (a {}; expected bool, int, float, str, list or dict)",
        v.get_type().name()?
    )))
}

fn to_python<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => {
            let dict = PyDict::new(py);
            for (k, item) in t {
                dict.set_item(k, to_python(py, item)?)?;
            }
            dict.into_any()
        }
    })
}
