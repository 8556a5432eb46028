# SPDX-License-Identifier: MIT
"""ussr.gym: the Gymnasium environment (docs/gym.md)."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import ussr  # noqa: E402
import ussr.gym  # noqa: E402
from ussr.gym import UssrEnv  # noqa: E402
from ussr.reward import planar_velocity  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[2] / "docs" / "examples" / "gym_two_wheeler.py"

# the two-wheeler driving as the car controller drives it: the driver holds, the wheels turn opposite ways
DRIVE = np.array([0.0, 1.0, -1.0], dtype=np.float32)


def trajectory(env, seed, actions):
    """Observations (as bytes), rewards and end flags of one episode from reset(seed)."""
    obs, _ = env.reset(seed=seed)
    out = [obs.tobytes()]
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        out.append((obs.tobytes(), r, term, trunc))
    return out


def random_actions(n, size, seed=0):
    return list(np.random.default_rng(seed).uniform(-1, 1, (n, size)).astype(np.float32))


def test_check_env_passes():
    from gymnasium.utils.env_checker import check_env

    env = UssrEnv("two-wheeler", episode_steps=20)
    check_env(env, skip_render_check=True)
    env.close()


def test_make_by_id_and_spaces():
    env = gymnasium.make("ussr/Robot-v0", robot="two-wheeler")
    inner = env.unwrapped
    assert isinstance(inner, UssrEnv)
    assert inner.joint_names == ["driver", "wheel_left", "wheel_right"]
    assert env.action_space.shape == (3,) and env.action_space.dtype == np.float32
    # 3 joint angles, 3 tilts per module, 8 connectors per ATRON
    assert env.observation_space.shape == (3 + 9 + 24,)
    assert len(inner.observation_names) == env.observation_space.shape[0]
    assert inner.control_period == pytest.approx(0.1)
    obs, info = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    assert set(info) == {"time", "center_of_mass", "velocity"}  # and "tilt" with max_tilt
    env.close()


def test_seeded_resets_are_bit_for_bit_repeatable():
    env = UssrEnv("two-wheeler", episode_steps=30)
    actions = random_actions(30, 3)
    first = trajectory(env, 7, actions)
    assert first[-1][3], "the episode is truncated after episode_steps"
    assert trajectory(env, 7, actions) == first  # the same environment, reset again
    other = UssrEnv("two-wheeler", episode_steps=30)
    assert trajectory(other, 7, actions) == first  # a fresh one
    # without a seed, resets draw their world seeds from the generator the last seed set
    env.reset(seed=3)
    after_a = trajectory(env, None, actions)
    other.reset(seed=3)
    assert trajectory(other, None, actions) == after_a
    env.close()
    other.close()


def test_the_reward_is_eq5_over_the_step_and_driving_earns_it():
    env = UssrEnv("two-wheeler")
    _, info = env.reset(seed=1)
    com = info["center_of_mass"]
    returns = []
    for _ in range(50):
        _, r, _, _, info = env.step(DRIVE)
        assert r == planar_velocity(com[:2], info["center_of_mass"][:2], env.control_period)
        assert r == info["velocity"]
        com = info["center_of_mass"]
        returns.append(r)
    # the car drives at about 6 cm/s (the rubber-ring wheels at their full speed); held joints earn ~0
    assert 0.04 < np.mean(returns[10:]) < 0.08, np.mean(returns[10:])
    env.reset(seed=1)
    held = [env.step(np.zeros(3, dtype=np.float32))[1] for _ in range(20)]
    assert max(held[5:]) < 1e-3
    env.close()


def test_action_modes_per_module_kind():
    # ATRON: velocity, a fraction of the joint's maximum speed (pi/3 rad/s for a plain ATRON)
    env = UssrEnv(
        ussr.parse_description(
            '<ussr version="1"><world gravity="0"/><robot><module name="a" cell="0 0 0"/></robot></ussr>'
        )
    )
    env.reset(seed=1)
    env.step(np.array([1.0], np.float32))  # up to speed
    before = env.sim.world.joint_angle(0)
    env.step(np.array([1.0], np.float32))
    turned = math.remainder(env.sim.world.joint_angle(0) - before, 2 * math.pi)
    assert turned == pytest.approx(math.pi / 3 * env.control_period, rel=0.1)
    env.close()
    # M-TRAN: two joints each, a target across the range (+-90 degrees about straight)
    env = UssrEnv("mtran-walker")
    assert all(mode == "position" for _, _, mode, _ in env._joints)
    assert env.action_space.shape == (2 * len(env.sim.modules),)
    env.reset(seed=1)
    target = np.zeros(env.action_space.shape, np.float32)
    target[0], target[1] = 1.0, -0.5
    for _ in range(20):
        env.step(target)
    assert math.degrees(env.sim.world.joint_angle(0, 0)) == pytest.approx(90, abs=3)
    assert math.degrees(env.sim.world.joint_angle(0, 1)) == pytest.approx(-45, abs=3)
    env.close()
    # every joint by velocity, or by position
    assert {m for _, _, m, _ in UssrEnv("mtran-walker", action_mode="velocity")._joints} == {"velocity"}
    assert {m for _, _, m, _ in UssrEnv("two-wheeler", action_mode="position")._joints} == {"position"}


def progress_x(env):
    """Speed along +x over the step [m/s]: a reward function in place of Eq. 5."""
    return float(env.supervisor.last[0] - env.step_start[0]) / env.control_period


def test_max_tilt_terminates_and_a_reward_function_replaces_eq5():
    # the wheels of a driving two-wheeler turn over: two of its three modules tilt
    env = UssrEnv("two-wheeler", max_tilt=30, reward=progress_x)
    _, info = env.reset(seed=1)
    for k in range(200):  # noqa: B007 (k is read after the loop)
        x = info["center_of_mass"][0]
        _, r, term, trunc, info = env.step(DRIVE)
        assert r == pytest.approx((info["center_of_mass"][0] - x) / env.control_period, abs=1e-12)
        if term:
            break
    assert term and not trunc and info["tilt"] > 30 and k < 150
    with pytest.raises(RuntimeError, match="reset"):
        env.step(DRIVE)
    env.close()


def test_vector_env_over_worker_processes_matches_single_envs():
    actions = random_actions(12, 3, seed=5)
    envs = ussr.gym.make_vec("two-wheeler", 2, episode_steps=12)
    try:
        obs, _ = envs.reset(seed=11)  # environment i: seed 11 + i
        got = [[obs[i].tobytes()] for i in range(2)]
        for a in actions:
            obs, r, term, trunc, _ = envs.step(np.stack([a, -a]))
            for i in range(2):
                got[i].append((obs[i].tobytes(), float(r[i]), bool(term[i]), bool(trunc[i])))
    finally:
        envs.close()
    env = UssrEnv("two-wheeler", episode_steps=12)
    assert got[0] == trajectory(env, 11, actions)
    assert got[1] == trajectory(env, 12, [-a for a in actions])
    env.close()


def test_gymnasium_make_vec_async():
    envs = gymnasium.make_vec("ussr/Robot-v0", num_envs=2, vectorization_mode="async", robot="two-wheeler")
    try:
        obs, _ = envs.reset(seed=1)
        assert obs.shape == (2, 36)
        obs, r, *_ = envs.step(np.stack([DRIVE, DRIVE]))
        assert r.shape == (2,)
    finally:
        envs.close()


def test_bad_arguments_give_clear_errors():
    with pytest.raises(ussr.DescriptionError, match="no bundled robot of that name"):
        UssrEnv("unicycle")
    with pytest.raises(ussr.DescriptionError, match="no bundled robot"):
        gymnasium.make("ussr/Robot-v0", robot="unicycle")
    with pytest.raises(ValueError, match="action_mode must be one of auto, velocity, position"):
        UssrEnv("two-wheeler", action_mode="torque")
    with pytest.raises(ValueError, match="frame_skip must be an integer >= 1"):
        UssrEnv("two-wheeler", frame_skip=0)
    with pytest.raises(ValueError, match="render_mode must be None"):
        UssrEnv("two-wheeler", render_mode="human")
    with pytest.raises(ValueError, match="num_envs"):
        ussr.gym.make_vec("two-wheeler", 0)
    with pytest.raises(ussr.DescriptionError, match="no bundled robot"):  # in this process, not a worker
        ussr.gym.make_vec("unicycle", 2)
    env = UssrEnv("two-wheeler")
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(DRIVE)
    env.reset(seed=1)
    wrong_shape = r"shape \(3,\).*\(driver, wheel_left, wheel_right\), got shape \(2,\)"
    with pytest.raises(ValueError, match=wrong_shape):
        env.step(np.zeros(2))
    with pytest.raises(ValueError, match="not finite .* for wheel_left"):
        env.step(np.array([0.0, np.nan, 0.0]))
    with pytest.raises(ValueError, match="not finite"):
        env.step(np.array([np.inf, 0.0, 0.0]))
    with pytest.raises(TypeError, match="action must be numbers"):
        env.step(["fast", "slow", "stop"])
    with pytest.raises(ValueError, match="seed must be an integer"):
        env.reset(seed=-1)
    # out of range is clipped, like most Box environments
    env.step(np.array([0.0, 5.0, -5.0]))
    env.close()


def test_example_trains_in_quick_mode():
    pytest.importorskip("cma")
    out = subprocess.run([sys.executable, str(EXAMPLE), "--quick"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[1].startswith("gen") and lines[2].split()[0] == "1" and lines[3].split()[0] == "2"
    assert "final policy" in lines[-1] and "car drive" in lines[-1]


def test_the_documented_snippets_run():
    root = Path(__file__).resolve().parents[2]
    blocks = []
    for doc in (root / "README.md", root / "docs" / "gym.md"):
        parts = doc.read_text().split("```python\n")[1:]
        blocks += [p.split("```")[0] for p in parts if "ussr.gym" in p.split("```")[0]]
    assert len(blocks) >= 3
    for code in blocks:
        namespace = {}
        exec(compile(code, "<doc>", "exec"), namespace)
        for value in namespace.values():
            if isinstance(value, (gymnasium.Env, gymnasium.vector.VectorEnv)):
                value.close()


def test_built_in_behaviours_are_off_and_the_model_is_left_as_it_was():
    model = ussr.load("snake")  # its modules sweep by built-in behaviour
    env = UssrEnv(model)
    for _ in range(2):
        env.reset(seed=1)
        for _ in range(10):
            env.step(np.zeros(env.action_space.shape, np.float32))  # every joint at speed 0
        assert np.abs(env.sim.joint_angles).max() < 1e-3
    assert model.modules[0].behaviour == "sweep 90 4"
    env.close()
