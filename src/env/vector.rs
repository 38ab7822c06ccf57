//! Many environments of one task stepped together, in parallel over the cores, with
//! gymnasium 1.x's autoreset modes.

use std::sync::Arc;

use rayon::prelude::*;

use super::{Env, EnvError, Outcome, Task};

/// What happens to an environment whose episode ended (gymnasium's `AutoresetMode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Autoreset {
    /// The step after the end resets it: that step ignores its action and gives the first
    /// observation, reward 0, neither terminated nor truncated.
    NextStep,
    /// The ending step resets it at once: it gives the first observation of the next
    /// episode, the last one of the ended episode beside it.
    SameStep,
    /// Never: the caller resets it ([`VecEnv::reset`] with a mask).
    Disabled,
}

/// Where one [`VecEnv::step`] writes, one row per environment.
pub struct Batch<'a> {
    /// N × observation length.
    pub observations: &'a mut [f32],
    pub rewards: &'a mut [f64],
    pub terminated: &'a mut [bool],
    pub truncated: &'a mut [bool],
    /// With [`Autoreset::SameStep`]: the ended episodes' last observations (rows of the
    /// environments that ended; others are left as they were). Unused otherwise.
    pub final_observations: &'a mut [f32],
}

/// N environments of one task.
pub struct VecEnv {
    envs: Vec<Env>,
    mode: Autoreset,
    /// Whose episode ended on the last step (reset on this one, with `NextStep`).
    ended: Vec<bool>,
    observation_len: usize,
    action_len: usize,
}

/// Environments stepped by one worker at a time: enough that rayon's hand-off (a few µs)
/// is small beside the steps (about 1 µs each).
const CHUNK: usize = 64;

impl VecEnv {
    /// `count` environments of `task`, each truncating after `max_steps` steps if given.
    pub fn new(task: Arc<Task>, count: usize, max_steps: Option<u32>, mode: Autoreset) -> Self {
        let observation_len = task.observation_len();
        let action_len = task.joint_count();
        Self {
            envs: (0..count)
                .map(|_| Env::new(Arc::clone(&task), max_steps))
                .collect(),
            mode,
            ended: vec![false; count],
            observation_len,
            action_len,
        }
    }

    pub fn len(&self) -> usize {
        self.envs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    pub fn mode(&self) -> Autoreset {
        self.mode
    }

    pub fn envs(&self) -> &[Env] {
        &self.envs
    }

    /// Resets every environment (`mask` None) or those marked in `mask`, environment i from
    /// seed `seed + i` if a seed is given, and writes their first observations into
    /// `observations` (the rows of the others are left as they were).
    pub fn reset(&mut self, seed: Option<u64>, mask: Option<&[bool]>, observations: &mut [f32]) {
        self.reset_each(
            |i| seed.map(|s| s.wrapping_add(i as u64)),
            mask,
            observations,
        );
    }

    /// [`Self::reset`] with environment i seeded from `seed(i)` (`None` continues its
    /// stream).
    pub fn reset_each(
        &mut self,
        seed: impl Fn(usize) -> Option<u64>,
        mask: Option<&[bool]>,
        observations: &mut [f32],
    ) {
        let o = self.observation_len;
        for (i, (env, row)) in self
            .envs
            .iter_mut()
            .zip(observations.chunks_exact_mut(o))
            .enumerate()
        {
            if mask.is_none_or(|mask| mask.get(i).copied().unwrap_or(false)) {
                env.reset(seed(i));
                env.observe(row);
                self.ended[i] = false;
            }
        }
    }

    /// Steps every environment under its row of `actions` (N × joints), writing into
    /// `batch`. The first error (a state gone non-finite) is given, naming the
    /// environment; the others have stepped.
    pub fn step(&mut self, actions: &[f32], batch: Batch<'_>) -> Result<(), EnvError> {
        let (o, a) = (self.observation_len, self.action_len);
        let n = self.envs.len();
        let mode = self.mode;
        let sizes = [
            ("actions", actions.len(), n * a),
            ("observations", batch.observations.len(), n * o),
            ("rewards", batch.rewards.len(), n),
            ("terminated", batch.terminated.len(), n),
            ("truncated", batch.truncated.len(), n),
        ];
        for (name, got, wanted) in sizes {
            if got != wanted {
                return Err(EnvError::Invalid(format!(
                    "{name} has {got} entries for {n} environments (wanted {wanted})"
                )));
            }
        }
        if mode == Autoreset::SameStep && batch.final_observations.len() != n * o {
            return Err(EnvError::Invalid(format!(
                "final_observations has {} entries for {n} environments (wanted {})",
                batch.final_observations.len(),
                n * o
            )));
        }
        let chunk = CHUNK.min(
            self.envs
                .len()
                .div_ceil(rayon::current_num_threads())
                .max(1),
        );
        let Batch {
            observations,
            rewards,
            terminated,
            truncated,
            final_observations,
        } = batch;
        let finals: &mut [f32] = if mode == Autoreset::SameStep {
            final_observations
        } else {
            &mut []
        };
        let mut finals_rows: Vec<&mut [f32]> = finals.chunks_exact_mut(o).collect();
        finals_rows.resize_with(n, Default::default);
        let rows: Vec<Row<'_>> = self
            .envs
            .iter_mut()
            .zip(self.ended.iter_mut())
            .zip(actions.chunks_exact(a))
            .zip(observations.chunks_exact_mut(o))
            .zip(rewards.iter_mut())
            .zip(terminated.iter_mut())
            .zip(truncated.iter_mut())
            .zip(finals_rows)
            .map(
                |(((((((env, ended), action), observation), reward), term), trunc), last)| Row {
                    env,
                    ended,
                    action,
                    observation,
                    reward,
                    terminated: term,
                    truncated: trunc,
                    last,
                },
            )
            .collect();
        let mut rows = rows;
        rows.par_chunks_mut(chunk)
            .enumerate()
            .try_for_each(|(c, rows)| {
                for (k, row) in rows.iter_mut().enumerate() {
                    row.step(mode)
                        .map_err(|e| e.in_environment(c * chunk + k))?;
                }
                Ok(())
            })
    }
}

/// One environment's part of a step.
struct Row<'a> {
    env: &'a mut Env,
    ended: &'a mut bool,
    action: &'a [f32],
    observation: &'a mut [f32],
    reward: &'a mut f64,
    terminated: &'a mut bool,
    truncated: &'a mut bool,
    last: &'a mut [f32],
}

impl Row<'_> {
    fn step(&mut self, mode: Autoreset) -> Result<(), EnvError> {
        if mode == Autoreset::NextStep && *self.ended {
            self.env.reset(None);
            self.env.observe(self.observation);
            (*self.reward, *self.terminated, *self.truncated) = (0.0, false, false);
            *self.ended = false;
            return Ok(());
        }
        let Outcome {
            reward,
            terminated,
            truncated,
        } = self.env.step(self.action)?;
        self.env.observe(self.observation);
        (*self.reward, *self.terminated, *self.truncated) = (reward, terminated, truncated);
        *self.ended = terminated || truncated;
        if mode == Autoreset::SameStep && *self.ended {
            self.last.copy_from_slice(self.observation);
            self.env.reset(None);
            self.env.observe(self.observation);
            *self.ended = false;
        }
        Ok(())
    }
}
