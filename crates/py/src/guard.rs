//! No Rust panic reaches Python: the core runs inside [`unwinding`], and a panic becomes a
//! `RuntimeError` that names it (and asks for a bug report: a panic is always a bug here); an
//! optional dependency missing is an `ImportError` that says what needs it.

use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::exceptions::{PyImportError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyModule};

/// `f()`, or a `RuntimeError` if it panicked.
pub fn unwinding<T>(what: &str, f: impl FnOnce() -> T) -> Result<T, PyErr> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        let text = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".to_string());
        PyRuntimeError::new_err(format!(
            "rotorpath: internal error in {what} (a bug, please report it): {text}"
        ))
    })
}

/// `import name`, or an `ImportError` saying that `what` needs it (an optional dependency).
pub fn import_optional<'py>(
    py: Python<'py>,
    name: &str,
    what: &str,
) -> PyResult<Bound<'py, PyModule>> {
    PyModule::import(py, name).map_err(|e| {
        PyImportError::new_err(format!(
            "{what} needs {name}, which is not installed (pip install {name}): {e}"
        ))
    })
}

/// A pandas `DataFrame` of `columns` (`{name: array or list}`) in the order of `names`, or an
/// `ImportError` saying that `what` needs pandas.
pub fn data_frame<'py>(
    py: Python<'py>,
    what: &str,
    columns: Bound<'py, PyDict>,
    names: Vec<impl AsRef<str>>,
) -> PyResult<Bound<'py, PyAny>> {
    let pandas = import_optional(py, "pandas", what)?;
    let kwargs = PyDict::new(py);
    let names: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
    kwargs.set_item("columns", names)?;
    pandas.call_method("DataFrame", (columns,), Some(&kwargs))
}
