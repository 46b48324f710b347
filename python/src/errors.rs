//! The library's errors as the Python exceptions of `axlelife/_errors.py`.

use axlelife::Error;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `e` as a Python exception: `InputError` (with every problem's file, line, column, field and
/// value), `FileError`, `NumericalError`, `Error`; a stop on request as `KeyboardInterrupt`.
pub fn to_py(py: Python<'_>, e: Error) -> PyErr {
    if matches!(e, Error::Interrupted) {
        return PyKeyboardInterrupt::new_err(e.to_string());
    }
    let message = e.to_string();
    match exception(py, e, &message) {
        Ok(err) => err,
        Err(import_failed) => PyRuntimeError::new_err(format!("{message} ({import_failed})")),
    }
}

fn exception(py: Python<'_>, e: Error, message: &str) -> PyResult<PyErr> {
    let classes = py.import("axlelife._errors")?;
    let instance = match e {
        Error::Input(list) => {
            let problems = list
                .iter()
                .map(|p| problem(py, p))
                .collect::<PyResult<Vec<_>>>()?;
            classes.getattr("InputError")?.call1((message, problems))?
        }
        Error::Io { path, source } => classes.getattr("FileError")?.call1((
            message,
            path.display().to_string(),
            source.to_string(),
        ))?,
        Error::Numerical { .. } => classes.getattr("NumericalError")?.call1((message,))?,
        Error::Other(_) | Error::Interrupted => classes.getattr("Error")?.call1((message,))?,
    };
    Ok(PyErr::from_value(instance))
}

/// One problem as a dict of `InputError`'s attributes.
fn problem<'py>(py: Python<'py>, p: &axlelife::InputError) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("file", p.file.as_ref().map(|f| f.display().to_string()))?;
    d.set_item("line", p.line)?;
    d.set_item("column", p.column)?;
    d.set_item("field", p.field.as_deref())?;
    d.set_item("value", p.value.as_deref())?;
    d.set_item("message", &p.message)?;
    d.set_item("text", p.to_string())?;
    Ok(d)
}

/// A panic in a worker thread (a bug) as `axlelife.Error`, never a crash of the interpreter.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    format!("internal error (a bug in axlelife, please report it): {what}")
}
