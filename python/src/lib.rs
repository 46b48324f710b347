//! `axlelife._axlelife`, the native half of the Python package. Thin by design: each function
//! loads its inputs with the library's loaders, calls the library function that the CLI command
//! calls, and returns an object holding the result, which gives the CLI's file contents
//! (`json_text`, tables as Parquet bytes) and writes the CLI's files (`write`). The Python half
//! (`axlelife/__init__.py`) makes dicts and polars DataFrames of them.

mod calls;
mod errors;
mod results;
mod runner;

use pyo3::prelude::*;

#[pymodule]
fn _axlelife(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", axlelife::cli::version_text())?;
    m.add_function(wrap_pyfunction!(calls::run, m)?)?;
    m.add_function(wrap_pyfunction!(calls::plan, m)?)?;
    m.add_function(wrap_pyfunction!(calls::uncertainty, m)?)?;
    m.add_function(wrap_pyfunction!(calls::check, m)?)?;
    m.add_function(wrap_pyfunction!(calls::diff, m)?)?;
    m.add_function(wrap_pyfunction!(calls::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(calls::wheel, m)?)?;
    m.add_function(wrap_pyfunction!(calls::read_report, m)?)?;
    m.add_class::<results::Report>()?;
    m.add_class::<results::Plan>()?;
    m.add_class::<results::Verdict>()?;
    m.add_class::<results::Diff>()?;
    m.add_class::<results::Simulation>()?;
    m.add_class::<results::WheelSpectrum>()?;
    m.add_class::<results::Uncertainty>()?;
    Ok(())
}
