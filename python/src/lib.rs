//! `armsim._armsim`: the Rust side of the Python package. Scenarios (load, simulate into
//! numpy arrays, frames, renders), and the environments of [`armsim::env`] stepped here with
//! the GIL released. The Python modules `armsim` and `armsim.envs` give these their
//! Pythonic and gymnasium shapes; nothing here is meant to be called directly.

mod environments;
mod scenario;

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    _armsim,
    ScenarioError,
    PyValueError,
    "A scenario that cannot be used, with the message `armsim check` gives."
);
create_exception!(
    _armsim,
    SimulationError,
    PyRuntimeError,
    "A run that failed: the state stopped being finite, or a render could not be written."
);

#[pymodule]
fn _armsim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<environments::Task>()?;
    m.add_class::<environments::Env>()?;
    m.add_class::<environments::VecEnv>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
