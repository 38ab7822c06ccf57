//! A checked scenario in Python: its run as numpy arrays, its frames, its renders.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use armsim::ArmPainter;
use armsim::deadline::Cancel;
use armsim::render::ProgressEvent;
use armsim::scenario::{OutputKind, Scenario as Checked};
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::{ScenarioError, SimulationError};

/// A painter and the frame size it paints.
type SizedPainter = ((u32, u32), Arc<ArmPainter>);

/// A scenario checked as `armsim check` checks it.
#[pyclass(module = "armsim._armsim", frozen)]
pub struct Scenario {
    pub(crate) inner: Arc<Checked>,
    /// The last frame size's painter (its background rasterized once), for scenarios whose
    /// frames have no variants or target pose to draw (see [`Scenario::frame`]).
    painter: Mutex<Option<SizedPainter>>,
}

impl Scenario {
    pub(crate) fn new(inner: Checked) -> Self {
        Self {
            inner: Arc::new(inner),
            painter: Mutex::new(None),
        }
    }

    fn painter(&self, size: (u32, u32)) -> PyResult<Arc<ArmPainter>> {
        let mut slot = self.painter.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((s, painter)) = slot.as_ref()
            && *s == size
        {
            return Ok(Arc::clone(painter));
        }
        let painter = Arc::new(ArmPainter::new(&self.inner, size, false).map_err(failure)?);
        *slot = Some((size, Arc::clone(&painter)));
        Ok(painter)
    }
}

fn scenario_error(errors: Vec<armsim::scenario::ScenarioError>) -> PyErr {
    let lines: Vec<String> = errors.iter().map(ToString::to_string).collect();
    ScenarioError::new_err(lines.join("\n"))
}

fn failure(error: impl std::fmt::Display) -> PyErr {
    SimulationError::new_err(error.to_string())
}

/// Rows of `columns` values as a C-ordered 2-d array.
fn matrix<'py>(
    py: Python<'py>,
    rows: usize,
    columns: usize,
    values: &[f64],
) -> Bound<'py, PyArray2<f64>> {
    debug_assert_eq!(values.len(), rows * columns);
    PyArray1::from_slice(py, values)
        .reshape([rows, columns])
        .expect("the length is rows × columns")
}

#[pymethods]
impl Scenario {
    /// Checks the TOML `text`, named `path` in messages.
    #[staticmethod]
    fn parse(py: Python<'_>, text: &str, path: PathBuf) -> PyResult<Self> {
        let text = text.to_owned();
        py.detach(|| Checked::parse_all(&text, &path))
            .map(Self::new)
            .map_err(scenario_error)
    }

    /// Reads and checks the scenario file `path`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        py.detach(|| Checked::load_all(&path))
            .map(Self::new)
            .map_err(scenario_error)
    }

    /// `base` with the `--set PATH=VALUE` assignments applied to its text, checked again.
    #[staticmethod]
    fn with_set(py: Python<'_>, base: &Scenario, assignments: Vec<String>) -> PyResult<Self> {
        let scenario = Arc::clone(&base.inner);
        py.detach(move || {
            let sets: Vec<&str> = assignments.iter().map(String::as_str).collect();
            let text = armsim::scenario::set::apply(&scenario.text, &sets).map_err(|error| {
                vec![armsim::scenario::ScenarioError {
                    file: scenario.path.clone(),
                    field: String::new(),
                    message: error.to_string(),
                }]
            })?;
            Checked::parse_all(&text, &scenario.path)
        })
        .map(Self::new)
        .map_err(scenario_error)
    }

    #[getter]
    fn text(&self) -> &str {
        &self.inner.text
    }

    #[getter]
    fn path(&self) -> PathBuf {
        self.inner.path.clone()
    }

    #[getter]
    fn title(&self) -> Option<String> {
        self.inner.title.clone()
    }

    #[getter]
    fn model(&self) -> &'static str {
        self.inner.model.name()
    }

    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration
    }

    #[getter]
    fn fps(&self) -> f64 {
        self.inner.fps
    }

    #[getter]
    fn joint_count(&self) -> usize {
        self.inner.joints.len()
    }

    /// One line per plain number that reads like a slip of units, as `armsim check` warns.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner
            .warnings
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    /// Each output's (kind, file): kind "animation" or a still's.
    #[getter]
    fn outputs(&self) -> Vec<(bool, String)> {
        self.inner
            .outputs
            .iter()
            .map(|o| {
                (
                    matches!(o.kind, OutputKind::Animation(_)),
                    o.file.display().to_string(),
                )
            })
            .collect()
    }

    /// The run: arrays at the scenario's frames (t = k / fps), or at `times` (s, not
    /// decreasing, within [0, duration]), with the summary's JSON for the frames' run.
    /// `window` (s) is the terminal velocity's averaging window, as `simulate --window`.
    #[pyo3(signature = (times=None, window=10.0))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        times: Option<PyReadonlyArray1<'py, f64>>,
        window: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !(window.is_finite() && window > 0.0) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "window must be a positive number of seconds (got {window})"
            )));
        }
        let scenario = Arc::clone(&self.inner);
        let times: Option<Vec<f64>> = times.map(|t| t.as_array().to_vec());
        let run = py.detach(move || run(&scenario, times.as_deref(), window))?;
        let (frames, n, dimension) = (run.t.len(), self.inner.joints.len(), run.dimension);
        let dict = PyDict::new(py);
        dict.set_item("t", PyArray1::from_slice(py, &run.t))?;
        dict.set_item("theta", matrix(py, frames, n, &run.theta))?;
        dict.set_item("omega", matrix(py, frames, n, &run.omega))?;
        dict.set_item("state", matrix(py, frames, dimension, &run.state))?;
        for (name, values) in [
            ("torque", &run.torque),
            ("friction", &run.friction),
            ("current", &run.current),
            ("voltage", &run.voltage),
        ] {
            dict.set_item(name, matrix(py, frames, n, values))?;
        }
        dict.set_item("kinetic", PyArray1::from_slice(py, &run.kinetic))?;
        dict.set_item("potential", PyArray1::from_slice(py, &run.potential))?;
        dict.set_item("summary_json", run.summary)?;
        Ok(dict)
    }

    /// The arm at `t` (s) as an animation frame of `width` × `height` px: RGBA, shape
    /// (height, width, 4).
    fn frame<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        width: u32,
        height: u32,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let scenario = Arc::clone(&self.inner);
        let frame = if ArmPainter::draws_alone(&scenario) && t.is_finite() {
            // The same pixels as draw_frame (the library's tests compare them), without
            // rasterizing the background again for every frame.
            let painter = self.painter((width, height))?;
            py.detach(move || painter.frame_of(&scenario, t))
                .map_err(failure)?
        } else {
            py.detach(move || armsim::draw_frame(&scenario, t, (width, height)))
                .map_err(failure)?
        };
        rgba_array(py, frame)
    }

    /// Renders every output into `out` as `armsim render` does (the scenario's folder, its
    /// summary, its kept text, the manifests and the gallery); gives the manifest entries
    /// as JSON and the warnings.
    fn render(&self, py: Python<'_>, out: PathBuf) -> PyResult<(String, Vec<String>)> {
        let scenario = Arc::clone(&self.inner);
        let report = py
            .detach(move || {
                armsim::render::render_scenarios(
                    std::slice::from_ref(&*scenario),
                    &out,
                    None,
                    &|_: ProgressEvent<'_>| {},
                )
            })
            .map_err(failure)?;
        if let Some(line) = report.invalid.first() {
            return Err(ScenarioError::new_err(line.clone()));
        }
        if let Some(line) = report.failed.first() {
            return Err(failure(line));
        }
        let json = serde_json::to_string(&report.artifacts).map_err(failure)?;
        Ok((json, report.warnings))
    }

    /// The still output `index`'s PNG bytes, as `render` writes a `.png` of it.
    fn still_png<'py>(&self, py: Python<'py>, index: usize) -> PyResult<Bound<'py, PyBytes>> {
        let scenario = Arc::clone(&self.inner);
        let bytes = py
            .detach(move || {
                let output = scenario
                    .outputs
                    .get(index)
                    .ok_or_else(|| format!("no output {index}"))?;
                let figure = armsim::draw_still(&scenario, output).map_err(|e| e.to_string())?;
                figure.png().map_err(|e| e.to_string())
            })
            .map_err(failure)?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// The animation output `index` as its file's bytes (GIF, APNG or MP4), rendered alone
    /// in a temporary folder (the default animation for `index` None), shrunk to fit
    /// within `size` if given.
    #[pyo3(signature = (index=None, size=None))]
    fn animation_bytes<'py>(
        &self,
        py: Python<'py>,
        index: Option<usize>,
        size: Option<(u32, u32)>,
    ) -> PyResult<(Bound<'py, PyBytes>, String)> {
        let scenario = Arc::clone(&self.inner);
        let (bytes, extension) = py
            .detach(move || animation_alone(&scenario, index, size))
            .map_err(failure)?;
        Ok((PyBytes::new(py, &bytes), extension))
    }
}

/// Renders one animation of `scenario` into a temporary folder and reads it back.
fn animation_alone(
    scenario: &Checked,
    index: Option<usize>,
    size: Option<(u32, u32)>,
) -> Result<(Vec<u8>, String), String> {
    let mut output = match index {
        Some(i) => scenario
            .outputs
            .get(i)
            .cloned()
            .ok_or_else(|| format!("no output {i}"))?,
        None => armsim::scenario::Output::default_animation(),
    };
    if !matches!(output.kind, OutputKind::Animation(_)) {
        return Err(format!(
            "output {} is not an animation",
            output.file.display()
        ));
    }
    if let Some((width, height)) = size {
        // A preview: at most this size, the animation's shape kept.
        let (w, h) = output.size;
        let shrink = f64::min(
            1.0,
            f64::min(
                f64::from(width) / f64::from(w),
                f64::from(height) / f64::from(h),
            ),
        );
        output.size = (
            ((f64::from(w) * shrink).round() as u32).max(1),
            ((f64::from(h) * shrink).round() as u32).max(1),
        );
        output.physical = None;
    }
    let mut alone = scenario.clone();
    alone.outputs = vec![output.clone()];
    let folder = tempfile::tempdir().map_err(|e| e.to_string())?;
    armsim::render::render_scenario(&alone, folder.path(), "alone", Cancel::never(), &|_| {})
        .map_err(|e| e.to_string())?;
    let path = folder.path().join(&output.file);
    let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let extension = Path::new(&output.file)
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok((bytes, extension))
}

pub(crate) fn rgba_array(py: Python<'_>, frame: armsim::Rgba) -> PyResult<Bound<'_, PyArray3<u8>>> {
    let (w, h) = (frame.width as usize, frame.height as usize);
    PyArray1::from_vec(py, frame.data)
        .reshape([h, w, 4])
        .map_err(|e| failure(e.to_string()))
}

/// What [`Scenario::simulate`] hands Python, row by row.
#[derive(Default)]
struct Run {
    t: Vec<f64>,
    theta: Vec<f64>,
    omega: Vec<f64>,
    state: Vec<f64>,
    dimension: usize,
    torque: Vec<f64>,
    friction: Vec<f64>,
    current: Vec<f64>,
    voltage: Vec<f64>,
    kinetic: Vec<f64>,
    potential: Vec<f64>,
    summary: Option<String>,
}

impl Run {
    fn push(&mut self, model: &dyn armsim::model::ArmModel, t: f64, full: &[f64], n: usize) {
        self.t.push(t);
        for i in 0..n {
            self.theta.push(full[2 * i]);
            self.omega.push(full[2 * i + 1]);
        }
        self.state.extend_from_slice(full);
        for signals in model.signals(t, full) {
            self.torque.push(signals.torque);
            self.friction.push(signals.friction);
            self.current.push(signals.current);
            self.voltage.push(signals.voltage);
        }
        let energy = model.arm().energy(full);
        self.kinetic.push(energy.kinetic);
        self.potential.push(energy.potential);
    }
}

fn run(scenario: &Checked, times: Option<&[f64]>, window: f64) -> PyResult<Run> {
    let model = scenario.build_model();
    let n = scenario.joints.len();
    let mut run = Run {
        dimension: scenario.initial_state().len(),
        ..Run::default()
    };
    match times {
        None => {
            let summary = armsim::simulate::simulate::<armsim::simulate::RunError>(
                scenario,
                window,
                Cancel::never(),
                |frame| {
                    run.push(model.as_ref(), frame.t, frame.full, n);
                    Ok(())
                },
            )
            .map_err(failure)?;
            run.summary = Some(serde_json::to_string(&summary).map_err(failure)?);
        }
        Some(times) => {
            if let Some(bad) = times
                .iter()
                .zip(times.iter().skip(1))
                .find(|(a, b)| a.partial_cmp(b).is_none_or(|o| o.is_gt()))
            {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "times must not decrease ({} then {})",
                    bad.0, bad.1
                )));
            }
            if let Some(t) = times
                .iter()
                .find(|t| !(0.0..=scenario.duration).contains(*t))
            {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "times must lie in [0, duration = {}] s (got {t})",
                    scenario.duration
                )));
            }
            let y0 = scenario.initial_state();
            let end = times.last().copied().unwrap_or(0.0);
            let mut trajectory = armsim::trajectory::Trajectory::new(
                model.as_ref(),
                &scenario.solver,
                Cancel::never(),
                0.0,
                &y0,
                end,
            );
            for &t in times {
                let state = trajectory
                    .state_at(t)
                    .map_err(|reason| {
                        failure(armsim::simulate::RunError {
                            file: scenario.path.clone(),
                            reason,
                        })
                    })?
                    .to_vec();
                run.push(model.as_ref(), t, &state, n);
            }
        }
    }
    Ok(run)
}
