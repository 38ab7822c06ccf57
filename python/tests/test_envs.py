"""armsim's gymnasium environments, checked by gymnasium's own code and against single
environments stepped one by one."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import armsim

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def make_all():
    yield "SwingUp", gym.make("armsim/SwingUp-v0", render_mode="rgb_array")
    yield "Reach", gym.make("armsim/Reach-v0", render_mode="rgb_array")
    yield "Arm rigid", gym.make(
        "armsim/Arm-v0", scenario=SCENARIOS / "double_pendulum.toml", angle_noise=0.05, render_mode="rgb_array"
    )
    yield "Arm motor", gym.make(
        "armsim/Arm-v0", scenario=SCENARIOS / "dc_motor_spinup.toml", goal="reach", render_mode="rgb_array"
    )


@pytest.mark.parametrize("name,env", list(make_all()), ids=lambda v: v if isinstance(v, str) else "")
def test_gymnasium_checks_every_environment(name, env):
    check_env(env.unwrapped, skip_render_check=False)
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.shape == (400, 400, 3)
    # Not one colour: the arm is drawn.
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 10


def test_a_seed_gives_the_same_episode():
    env = gym.make("armsim/SwingUp-v0")
    rng = np.random.default_rng(0)
    actions = rng.uniform(-8, 8, size=(50, 2)).astype(np.float32)

    def episode(seed):
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        for action in actions:
            obs, reward, *_ = env.step(action)
            trace.extend([obs, [reward]])
        return np.concatenate([np.ravel(x) for x in trace])

    assert np.array_equal(episode(3), episode(3))
    assert not np.array_equal(episode(3), episode(4))


def test_spaces_and_rewards_are_as_documented():
    env = gym.make("armsim/SwingUp-v0")
    assert env.spec.max_episode_steps == 200
    assert np.allclose(env.action_space.high, [8, 8])
    obs, _ = env.reset(seed=0)
    assert obs.shape == (6,) and obs.dtype == np.float32
    # Hanging: cos q1 ≈ 0, sin q1 ≈ −1 (the first link points down), q2 ≈ 0.
    assert abs(obs[0]) < 0.11 and obs[1] < -0.99 and obs[2] > 0.99
    _, reward, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
    assert -1.0 < reward < -0.98 and not terminated and not truncated and info == {}
    steps = 1
    while not truncated:
        *_, truncated, _ = env.step(np.zeros(2, dtype=np.float32))
        steps += 1
    assert steps == 200
    reach = gym.make("armsim/Reach-v0")
    obs, _ = reach.reset(seed=1)
    assert obs.shape == (10,)
    target, offset = obs[6:8], obs[8:10]
    assert 0.2 - 1e-6 <= np.hypot(*target) <= 0.9 + 1e-6
    tip = reach.unwrapped._core.tip
    assert np.allclose(offset, np.subtract(tip, target), atol=1e-6)


def test_arm_v0_takes_motor_voltages_and_refuses_controllers():
    env = gym.make("armsim/Arm-v0", scenario=SCENARIOS / "dc_motor_spinup.toml")
    assert env.unwrapped.task.motors == [True]
    with pytest.raises(ValueError, match="controller"):
        gym.make("armsim/Arm-v0", scenario=SCENARIOS / "dc_servo_step.toml")
    with pytest.raises(armsim.ScenarioError, match="cannot read"):
        gym.make("armsim/Arm-v0", scenario=SCENARIOS / "missing.toml")


def singles(env_id, n, mode, **kwargs):
    return gym.vector.SyncVectorEnv(
        [lambda: gym.make(env_id, **kwargs) for _ in range(n)], autoreset_mode=mode
    )


@pytest.mark.parametrize("env_id", ["armsim/SwingUp-v0", "armsim/Reach-v0"])
@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP, AutoresetMode.DISABLED])
def test_the_vector_env_steps_as_single_envs_do(env_id, mode):
    n, steps = 6, 60
    # Short episodes, so that every mode resets several times.
    vector = gym.make_vec(env_id, num_envs=n, max_episode_steps=9, autoreset_mode=mode)
    assert vector.metadata["autoreset_mode"] == mode
    reference = singles(env_id, n, mode, max_episode_steps=9)
    obs, _ = vector.reset(seed=11)
    expected, _ = reference.reset(seed=11)
    assert np.array_equal(obs, expected)
    rng = np.random.default_rng(5)
    high = vector.single_action_space.high
    ended = np.zeros(n, dtype=bool)
    resets = 0
    for k in range(steps):
        if mode == AutoresetMode.DISABLED and ended.any():
            options = {"reset_mask": ended.copy()}
            obs, _ = vector.reset(options=dict(options))
            expected, _ = reference.reset(options=dict(options))
            assert np.array_equal(obs, expected), k
            resets += ended.sum()
        actions = (rng.uniform(-1.5, 1.5, size=(n, 2)) * high).astype(np.float32)
        got = vector.step(actions)
        want = reference.step(actions)
        for a, b in zip(got[:4], want[:4]):
            assert np.array_equal(a, b), (k, a, b)
        assert got[0].dtype == want[0].dtype and got[1].dtype == want[1].dtype
        ended = np.logical_or(got[2], got[3])
        infos, expected_infos = got[4], want[4]
        assert set(infos) == set(expected_infos), (k, infos, expected_infos)
        if "final_obs" in infos:
            assert np.array_equal(infos["_final_obs"], expected_infos["_final_obs"])
            for i in np.flatnonzero(infos["_final_obs"]):
                assert np.array_equal(infos["final_obs"][i], expected_infos["final_obs"][i])
            resets += infos["_final_obs"].sum()
        if mode == AutoresetMode.NEXT_STEP:
            resets += ended.sum()
    assert resets >= n


def test_the_vector_env_renders_and_checks_its_arguments():
    vector = gym.make_vec("armsim/Reach-v0", num_envs=3, render_mode="rgb_array", render_size=(120, 100))
    vector.reset(seed=0)
    frames = vector.render()
    assert len(frames) == 3 and all(f.shape == (100, 120, 3) for f in frames)
    # Different targets, different frames.
    assert not np.array_equal(frames[0], frames[1])
    with pytest.raises(ValueError, match="shape"):
        vector.step(np.zeros((2, 2), dtype=np.float32))
    with pytest.raises(TypeError, match="reset_mask"):
        vector.reset(options={"reset_mask": [True, False, True]})
    # Any float array or nested list of the right shape is an action.
    vector.step([[0.1, 0.2]] * 3)
    vector.step(np.zeros((3, 2)))


def test_bad_actions_raise_exceptions_not_aborts():
    env = gym.make("armsim/SwingUp-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="2 numbers"):
        env.step(np.zeros(3, dtype=np.float32))
    with pytest.raises((TypeError, ValueError)):
        env.step("left")
    with pytest.raises(ValueError, match="seed"):
        env._core.reset(-1)
    with pytest.raises(gym.error.Error, match="Seed"):
        env.reset(seed=-1)
    # A NaN is a policy gone wrong: refused. Out of range is clipped to the bound.
    with pytest.raises(ValueError, match=r"action\[0\] is NaN"):
        env.step(np.array([np.nan, 1.0], dtype=np.float32))
    obs, reward, *_ = env.step(np.array([-1e9, 1e9], dtype=np.float32))
    assert np.isfinite(obs).all() and np.isfinite(reward)
    # Any int-like seed; a non-contiguous action.
    env._core.reset(np.int64(3))
    env.step(np.zeros((2, 2), dtype=np.float32)[:, 0])


def test_the_registered_tasks_take_options_and_refuse_others():
    env = gym.make("armsim/SwingUp-v0", dt=0.02, action_limits=[2.0, 3.0])
    assert env.unwrapped.task.dt == 0.02 and np.allclose(env.action_space.high, [2, 3])
    with pytest.raises(TypeError, match="Arm-v0"):
        gym.make("armsim/SwingUp-v0", goal="reach")
    with pytest.raises(TypeError, match="unknown option"):
        gym.make("armsim/Reach-v0", tolerence=0.1)
    # With no option given, the same task as the defaults written out.
    plain = gym.make("armsim/Reach-v0").unwrapped.task
    spelled = gym.make("armsim/Reach-v0", dt=0.05).unwrapped.task
    for name in ("dt", "substeps", "action_limits", "goal", "observation_len"):
        assert getattr(plain, name) == getattr(spelled, name), name
    a, b = gym.make("armsim/Reach-v0"), gym.make("armsim/Reach-v0", dt=0.05)
    assert np.array_equal(a.reset(seed=4)[0], b.reset(seed=4)[0])


def test_an_inductive_motor_arm_survives_random_actions():
    env = gym.make("armsim/Arm-v0", scenario=SCENARIOS / "dc_motor_spinup.toml")
    assert env.unwrapped.task.substeps >= 50
    env.reset(seed=0)
    env.action_space.seed(0)
    for _ in range(100):
        obs, *_ = env.step(env.action_space.sample())
    assert np.isfinite(obs).all()


def test_scenarios_pickle_and_arm_v0_runs_for_the_scenario_duration():
    import pickle

    scenario = armsim.load(SCENARIOS / "one_joint.toml")
    again = pickle.loads(pickle.dumps(scenario))
    assert again.text == scenario.text and again.path == scenario.path
    steps = int(np.ceil(scenario.duration / 0.05))
    single = gym.make("armsim/Arm-v0", scenario=scenario, max_episode_steps=10 * steps)
    vector = gym.make_vec("armsim/Arm-v0", num_envs=2, scenario=scenario, max_episode_steps=10 * steps)
    single.reset(seed=0)
    vector.reset(seed=0)
    for k in range(1, steps + 1):
        *_, truncated, _ = single.step(single.action_space.sample() * 0)
        _, _, _, truncated_vector, _ = vector.step(np.zeros((2, 1), dtype=np.float32))
        assert truncated == (k == steps) and truncated_vector.all() == (k == steps), k


def test_an_env_copies_and_pickles_and_continues_the_same_episode():
    import copy
    import pickle

    env = gym.make("armsim/Arm-v0", scenario=armsim.load(SCENARIOS / "double_pendulum.toml"), angle_noise=0.1)
    env.reset(seed=2)
    for _ in range(3):
        env.step(np.array([1.0, -1.0], dtype=np.float32))
    for twin in (copy.deepcopy(env), pickle.loads(pickle.dumps(env))):
        original = copy.deepcopy(env)
        for _ in range(10):
            a = np.array([0.5, 0.25], dtype=np.float32)
            assert np.array_equal(original.step(a)[0], twin.step(a)[0])
    # A shallow copy would share the Rust core: a deep one does not.
    deep = copy.deepcopy(env.unwrapped)
    deep.step(np.zeros(2, dtype=np.float32))
    assert not np.array_equal(deep.state, env.unwrapped.state)
