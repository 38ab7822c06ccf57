//! The environments of [`armsim::env`] for Python: one arm stepped per call ([`Env`]), or
//! N arms in one call over the cores with the GIL released ([`VecEnv`]), writing straight
//! into numpy arrays.

use std::sync::Arc;

use armsim::ArmPainter;
use armsim::env::{self, Autoreset, Batch, EnvError, Goal, Options};
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::SimulationError;
use crate::scenario::{Scenario, rgba_array};

fn env_error(error: EnvError) -> PyErr {
    match error {
        EnvError::Scenario(e) => crate::ScenarioError::new_err(e.to_string()),
        EnvError::Invalid(message) => PyValueError::new_err(message),
        e @ (EnvError::NonFinite { .. } | EnvError::Failed(_)) => {
            SimulationError::new_err(e.to_string())
        }
    }
}

/// An arm, its reward and its control step, shared by the environments made from it.
#[pyclass(module = "armsim._armsim", frozen)]
pub struct Task {
    inner: Arc<env::Task>,
}

#[pymethods]
impl Task {
    /// `armsim/SwingUp-v0`'s task.
    #[staticmethod]
    fn swing_up() -> Self {
        Self {
            inner: Arc::new(env::Task::swing_up()),
        }
    }

    /// `armsim/Reach-v0`'s task.
    #[staticmethod]
    fn reach() -> Self {
        Self {
            inner: Arc::new(env::Task::reach()),
        }
    }

    /// A task on the arm of `scenario` (see `armsim.envs.ArmEnv`).
    #[staticmethod]
    #[pyo3(signature = (scenario, goal="swing_up", dt=0.05, substeps=None, action_limits=None, angle_noise=0.0, rate_noise=0.0, tolerance=0.05))]
    #[allow(clippy::too_many_arguments)]
    fn from_scenario(
        scenario: &Scenario,
        goal: &str,
        dt: f64,
        substeps: Option<u32>,
        action_limits: Option<Vec<f64>>,
        angle_noise: f64,
        rate_noise: f64,
        tolerance: f64,
    ) -> PyResult<Self> {
        let goal = match goal {
            "swing_up" => Goal::SwingUp,
            "reach" => Goal::Reach { tolerance },
            other => {
                return Err(PyValueError::new_err(format!(
                    "goal must be \"swing_up\" or \"reach\" (got {other:?})"
                )));
            }
        };
        let options = Options {
            goal,
            dt,
            substeps,
            action_limits,
            angle_noise,
            rate_noise,
        };
        env::Task::from_scenario((*scenario.inner).clone(), options)
            .map(|task| Self {
                inner: Arc::new(task),
            })
            .map_err(env_error)
    }

    #[getter]
    fn observation_len(&self) -> usize {
        self.inner.observation_len()
    }

    #[getter]
    fn joint_count(&self) -> usize {
        self.inner.joint_count()
    }

    #[getter]
    fn action_limits(&self) -> Vec<f64> {
        self.inner.action_limits().to_vec()
    }

    #[getter]
    fn motors(&self) -> Vec<bool> {
        (0..self.inner.joint_count())
            .map(|i| self.inner.is_motor(i))
            .collect()
    }

    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    #[getter]
    fn substeps(&self) -> u32 {
        self.inner.substeps()
    }

    #[getter]
    fn arm_reach(&self) -> f64 {
        self.inner.scenario().arm.reach()
    }

    #[getter]
    fn goal(&self) -> &'static str {
        match self.inner.goal() {
            Goal::SwingUp => "swing_up",
            Goal::Reach { .. } => "reach",
        }
    }

    #[getter]
    fn scenario(&self) -> Scenario {
        Scenario::new(self.inner.scenario().clone())
    }
}

/// An action as f32s: a float32 array is read in place, anything else converted.
fn action_values(action: &Bound<'_, PyAny>, joints: usize, out: &mut [f32]) -> PyResult<()> {
    if let Ok(array) = action.cast::<PyArray1<f32>>() {
        let array = array.readonly();
        let view = array.as_array();
        return copy_action(view.iter().copied(), view.len(), joints, out);
    }
    if let Ok(array) = action.extract::<PyReadonlyArray1<'_, f64>>() {
        let view = array.as_array();
        return copy_action(view.iter().map(|&v| v as f32), view.len(), joints, out);
    }
    let values: Vec<f64> = match action.extract::<Vec<f64>>() {
        Ok(values) => values,
        Err(_) => match action.extract::<f64>() {
            Ok(value) => vec![value],
            Err(_) => {
                let numpy = action.py().import("numpy")?;
                let converted = numpy
                    .call_method1("asarray", (action, "float64"))?
                    .call_method0("ravel")?;
                converted.extract::<Vec<f64>>().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "an action is {joints} numbers (got {})",
                        action
                            .get_type()
                            .name()
                            .map_or("?".into(), |n| n.to_string())
                    ))
                })?
            }
        },
    };
    let count = values.len();
    copy_action(values.into_iter().map(|v| v as f32), count, joints, out)
}

fn copy_action(
    values: impl Iterator<Item = f32>,
    count: usize,
    joints: usize,
    out: &mut [f32],
) -> PyResult<()> {
    if count != joints {
        return Err(PyValueError::new_err(format!(
            "an action is {joints} numbers, one per joint (got {count})"
        )));
    }
    for (slot, value) in out.iter_mut().zip(values) {
        *slot = value;
    }
    Ok(())
}

/// A seed as gymnasium gives it: None or an int ≥ 0 (taken modulo 2⁶⁴).
fn seed_value(seed: Option<&Bound<'_, PyAny>>) -> PyResult<Option<u64>> {
    let Some(seed) = seed.filter(|s| !s.is_none()) else {
        return Ok(None);
    };
    // An int, or anything that is one (numpy's integers): `__index__`, as `operator.index`.
    let seed = seed
        .call_method0("__index__")
        .map_err(|_| PyTypeError::new_err(format!("a seed is an int ≥ 0 (got {seed})")))?;
    if seed.lt(0)? {
        return Err(PyValueError::new_err(format!(
            "a seed is an int ≥ 0 (got {seed})"
        )));
    }
    let reduced = seed.call_method1("__mod__", (u64::MAX as u128 + 1,))?;
    reduced
        .extract::<u64>()
        .map(Some)
        .map_err(|_| PyTypeError::new_err(format!("a seed is an int ≥ 0 (got {seed})")))
}

/// Frames of an environment: a painter per size, made when first asked for.
#[derive(Default)]
struct Frames {
    painter: Option<((u32, u32), ArmPainter)>,
}

impl Frames {
    fn paint(
        &mut self,
        task: &env::Task,
        env: &env::Env,
        size: (u32, u32),
    ) -> PyResult<armsim::Rgba> {
        let target = matches!(task.goal(), Goal::Reach { .. });
        if self.painter.as_ref().is_none_or(|(s, _)| *s != size) {
            let painter = ArmPainter::new(task.scenario(), size, target)
                .map_err(|e| SimulationError::new_err(e.to_string()))?;
            self.painter = Some((size, painter));
        }
        let (_, painter) = self.painter.as_ref().expect("made above");
        let pose = if target {
            vec![(0.0, 0.0), env.target()]
        } else {
            Vec::new()
        };
        Ok(painter.paint(env.t(), env.state(), &pose))
    }
}

/// RGB (height, width, 3) from RGBA, as gymnasium's `rgb_array` wants.
fn rgb_array(py: Python<'_>, frame: armsim::Rgba) -> PyResult<Bound<'_, PyArray3<u8>>> {
    let (w, h) = (frame.width as usize, frame.height as usize);
    let rgb: Vec<u8> = frame
        .data
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    PyArray1::from_vec(py, rgb)
        .reshape([h, w, 3])
        .map_err(|e| SimulationError::new_err(e.to_string()))
}

/// An [`env::Snapshot`] as Python sees it.
type SnapshotTuple = (Vec<f64>, f64, u32, (f64, f64), u64, Vec<f64>);

/// One arm under an agent; `step` gives gymnasium's 5-tuple.
#[pyclass(module = "armsim._armsim")]
pub struct Env {
    inner: env::Env,
    action: Vec<f32>,
    observation: Vec<f32>,
    frames: Frames,
}

#[pymethods]
impl Env {
    #[new]
    #[pyo3(signature = (task, max_steps=None))]
    fn new(task: &Task, max_steps: Option<u32>) -> Self {
        let inner = env::Env::new(Arc::clone(&task.inner), max_steps);
        Self {
            action: vec![0.0; task.inner.joint_count()],
            observation: vec![0.0; task.inner.observation_len()],
            inner,
            frames: Frames::default(),
        }
    }

    /// Starts an episode and gives its first observation.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        self.inner.reset(seed_value(seed)?);
        self.inner.observe(&mut self.observation);
        Ok(PyArray1::from_slice(py, &self.observation))
    }

    /// (observation, reward, terminated, truncated, info).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let joints = self.action.len();
        action_values(action, joints, &mut self.action)?;
        let outcome = self.inner.step(&self.action).map_err(env_error)?;
        self.inner.observe(&mut self.observation);
        (
            PyArray1::from_slice(py, &self.observation),
            outcome.reward,
            outcome.terminated,
            outcome.truncated,
            PyDict::new(py),
        )
            .into_pyobject(py)
    }

    /// The arm now, RGB (height, width, 3).
    fn render<'py>(
        &mut self,
        py: Python<'py>,
        width: u32,
        height: u32,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let frame = self
            .frames
            .paint(self.inner.task(), &self.inner, (width, height))?;
        rgb_array(py, frame)
    }

    /// The arm now, RGBA (height, width, 4).
    fn render_rgba<'py>(
        &mut self,
        py: Python<'py>,
        width: u32,
        height: u32,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let frame = self
            .frames
            .paint(self.inner.task(), &self.inner, (width, height))?;
        rgba_array(py, frame)
    }

    /// (state, t, steps, target, random stream, input): all the environment holds.
    fn snapshot(&self) -> SnapshotTuple {
        let s = self.inner.snapshot();
        (s.state, s.t, s.steps, s.target, s.random, s.input)
    }

    /// Continues from a `snapshot()` of an environment of the same task.
    fn restore(&mut self, snapshot: SnapshotTuple) -> PyResult<()> {
        let (state, t, steps, target, random, input) = snapshot;
        self.inner
            .restore(&env::Snapshot {
                state,
                t,
                steps,
                target,
                random,
                input,
            })
            .map_err(env_error)
    }

    /// The whole state [θ₁, θ₁', …] (absolute angles) and the drives' entries.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.state())
    }

    #[getter]
    fn t(&self) -> f64 {
        self.inner.t()
    }

    #[getter]
    fn target(&self) -> (f64, f64) {
        self.inner.target()
    }

    #[getter]
    fn tip(&self) -> (f64, f64) {
        self.inner.tip()
    }
}

/// N arms of one task stepped in one call.
#[pyclass(module = "armsim._armsim")]
pub struct VecEnv {
    inner: env::VecEnv,
    observation_len: usize,
    joints: usize,
    /// The last observations (reset writes only the rows it resets).
    observations: Vec<f32>,
    frames: Vec<Frames>,
}

fn mode(name: &str) -> PyResult<Autoreset> {
    match name {
        "next_step" | "NextStep" => Ok(Autoreset::NextStep),
        "same_step" | "SameStep" => Ok(Autoreset::SameStep),
        "disabled" | "Disabled" => Ok(Autoreset::Disabled),
        other => Err(PyValueError::new_err(format!(
            "autoreset_mode must be next_step, same_step or disabled (got {other:?})"
        ))),
    }
}

#[pymethods]
impl VecEnv {
    #[new]
    #[pyo3(signature = (task, num_envs, max_steps=None, autoreset_mode="next_step"))]
    fn new(
        task: &Task,
        num_envs: usize,
        max_steps: Option<u32>,
        autoreset_mode: &str,
    ) -> PyResult<Self> {
        if num_envs == 0 || num_envs > 1 << 24 {
            return Err(PyValueError::new_err(format!(
                "num_envs must be 1 to {} (got {num_envs})",
                1 << 24
            )));
        }
        let inner = env::VecEnv::new(
            Arc::clone(&task.inner),
            num_envs,
            max_steps,
            mode(autoreset_mode)?,
        );
        let observation_len = task.inner.observation_len();
        Ok(Self {
            inner,
            observation_len,
            joints: task.inner.joint_count(),
            observations: vec![0.0; num_envs * observation_len],
            frames: (0..num_envs).map(|_| Frames::default()).collect(),
        })
    }

    /// Resets all environments, or those marked in `mask` (a bool array), environment i
    /// from `seeds[i]` (None continues its stream); gives every environment's observation.
    #[pyo3(signature = (seeds, mask=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Vec<Option<Bound<'py, PyAny>>>,
        mask: Option<PyReadonlyArray1<'py, bool>>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let n = self.inner.len();
        if seeds.len() != n {
            return Err(PyValueError::new_err(format!(
                "{} seeds for {n} environments",
                seeds.len()
            )));
        }
        let seeds: Vec<Option<u64>> = seeds
            .iter()
            .map(|s| seed_value(s.as_ref()))
            .collect::<PyResult<_>>()?;
        let mask: Option<Vec<bool>> = mask.map(|m| m.as_array().to_vec());
        if let Some(mask) = &mask
            && mask.len() != n
        {
            return Err(PyValueError::new_err(format!(
                "reset_mask has {} entries for {n} environments",
                mask.len()
            )));
        }
        self.inner
            .reset_each(|i| seeds[i], mask.as_deref(), &mut self.observations);
        self.observation_array(py)
    }

    /// (observations, rewards, terminated, truncated, final observations or None): the
    /// last is an (N, observation) array with the ended episodes' last observations in
    /// their rows (same_step only).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let n = self.inner.len();
        let (o, a) = (self.observation_len, self.joints);
        let converted;
        let actions: PyReadonlyArray2<'py, f32> =
            match actions.extract::<PyReadonlyArray2<'py, f32>>() {
                Ok(array) => array,
                Err(_) => {
                    let numpy = py.import("numpy")?;
                    converted = numpy
                        .call_method1("ascontiguousarray", (actions, "float32"))?
                        .call_method1("reshape", ((n as isize, -1isize),))?;
                    converted.extract::<PyReadonlyArray2<'py, f32>>()?
                }
            };
        if actions.shape() != [n, a] {
            return Err(PyValueError::new_err(format!(
                "actions have shape {:?}; wanted ({n}, {a})",
                actions.shape()
            )));
        }
        let owned;
        let actions: &[f32] = match actions.as_slice() {
            Ok(slice) => slice,
            Err(_) => {
                owned = actions.as_array().iter().copied().collect::<Vec<f32>>();
                &owned
            }
        };
        let same_step = self.inner.mode() == Autoreset::SameStep;
        let observations = PyArray2::<f32>::zeros(py, [n, o], false);
        let rewards = PyArray1::<f64>::zeros(py, n, false);
        let terminated = PyArray1::<bool>::zeros(py, n, false);
        let truncated = PyArray1::<bool>::zeros(py, n, false);
        let finals = PyArray2::<f32>::zeros(py, [if same_step { n } else { 0 }, o], false);
        {
            // SAFETY: the arrays were made just above and are not shared yet: nothing else
            // reads or writes them while these slices live.
            let (obs, rew, term, trunc, fin) = unsafe {
                (
                    observations.as_slice_mut().expect("contiguous"),
                    rewards.as_slice_mut().expect("contiguous"),
                    terminated.as_slice_mut().expect("contiguous"),
                    truncated.as_slice_mut().expect("contiguous"),
                    finals.as_slice_mut().expect("contiguous"),
                )
            };
            let inner = &mut self.inner;
            py.detach(|| {
                inner.step(
                    actions,
                    Batch {
                        observations: obs,
                        rewards: rew,
                        terminated: term,
                        truncated: trunc,
                        final_observations: fin,
                    },
                )
            })
            .map_err(env_error)?;
            self.observations.copy_from_slice(obs);
        }
        let finals: Bound<'py, PyAny> = if same_step {
            finals.into_any()
        } else {
            py.None().into_bound(py)
        };
        (observations, rewards, terminated, truncated, finals).into_pyobject(py)
    }

    /// Environment i's arm now, RGB (height, width, 3).
    fn render<'py>(
        &mut self,
        py: Python<'py>,
        index: usize,
        width: u32,
        height: u32,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let env = self
            .inner
            .envs()
            .get(index)
            .ok_or_else(|| PyValueError::new_err(format!("no environment {index}")))?;
        let frame = self.frames[index].paint(env.task(), env, (width, height))?;
        rgb_array(py, frame)
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.inner.len()
    }

    /// Every environment's whole state, one row each.
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let envs = self.inner.envs();
        let dimension = envs.first().map_or(0, |e| e.state().len());
        let values: Vec<f64> = envs
            .iter()
            .flat_map(|e| e.state().iter().copied())
            .collect();
        PyArray1::from_vec(py, values)
            .reshape([envs.len(), dimension])
            .expect("rows × dimension")
    }
}

impl VecEnv {
    fn observation_array<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        PyArray1::from_slice(py, &self.observations)
            .reshape([self.inner.len(), self.observation_len])
            .map_err(|e| SimulationError::new_err(e.to_string()))
    }
}
