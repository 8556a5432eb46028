# SPDX-License-Identifier: MIT
"""UssrEnv: a robot description as a Gymnasium environment (docs/gym.md)."""

from __future__ import annotations

import math
import os
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import gymnasium
import numpy as np
from gymnasium import spaces

from .. import _core
from ..reward import RewardSupervisor
from ..robots import load
from ..sim import Simulation

#: action modes: what an action value in [-1, 1] commands a joint to do
ACTION_MODES = ("auto", "velocity", "position")

#: connector states in the observation: latched 1, free 0, latch opening or closing 0.5
CONNECTOR_CODE = {
    _core.ConnectorState.idle: 0.0,
    _core.ConnectorState.connecting: 0.5,
    _core.ConnectorState.connected: 1.0,
    _core.ConnectorState.disconnecting: 0.5,
}

RewardFn = Callable[["UssrEnv"], float]


def _is_int(x) -> bool:
    return isinstance(x, (int, np.integer)) and not isinstance(x, bool)


class UssrEnv(gymnasium.Env):
    """A robot description as a Gymnasium environment: the modules' joints are the action space, their
    joint angles, tilt and connector states the observation, Eq. 5 of the paper the reward.

    Args:
        robot: a bundled robot name, a description file, or a Model (``ussr robots`` lists the bundled).
        robot_params: parameters of a generated robot, e.g. ``{"legs": 6}`` for ``"millipede"``.
        frame_skip: physics steps per environment step (the control period is frame_skip * dt,
            0.1 s by default at the bundled robots' dt of 0.01 s).
        episode_steps: environment steps per episode; the episode is then truncated (20 s by default).
        action_mode: ``"auto"`` (ATRON joints take a velocity, M-TRAN joints a position), ``"velocity"``
            (every joint: a fraction of its maximum speed) or ``"position"`` (every joint: a target angle
            across its range, the whole turn for an unlimited ATRON joint).
        reward: ``"eq5"`` (the paper's Eq. 5: the speed of the centre of mass in the horizontal plane over
            the step [m/s]) or a function of the environment that returns the step's reward (it may read
            ``env.sim``, ``env.step_start`` and ``env.supervisor.last``: the centre of mass (x, y) at the
            start and the end of the step).
        max_tilt: end the episode (terminated) when the robot's tilt, the median over its modules of how
            far each has turned from its starting up direction [deg], passes this; None: never.
        render_mode: only None (record a run with ``env.sim.record(...)``, watch it with ``env.sim.view()``).

    Attributes:
        sim: the Simulation (its world, modules, recording and live view).
        supervisor: the Eq. 5 reward supervisor of the episode (ussr.reward.RewardSupervisor).
        joint_names: one name per action entry, "module" (ATRON) or "module.j" (M-TRAN joint j).
        observation_names: one name per observation entry.
        control_period: simulated seconds per environment step [s].
    """

    metadata: Dict[str, Any] = {"render_modes": []}

    def __init__(
        self,
        robot: Union[str, "os.PathLike[str]", _core.Model] = "two-wheeler",
        *,
        robot_params: Optional[Dict[str, Any]] = None,
        frame_skip: int = 10,
        episode_steps: int = 200,
        action_mode: str = "auto",
        reward: Union[str, RewardFn] = "eq5",
        max_tilt: Optional[float] = None,
        render_mode: Optional[str] = None,
    ):
        if render_mode is not None:
            raise ValueError(
                f"render_mode must be None (no render modes; record with env.sim.record(PATH) "
                f"or watch with env.sim.view()), got {render_mode!r}"
            )
        if not (_is_int(frame_skip) and frame_skip >= 1):
            raise ValueError(
                f"frame_skip must be an integer >= 1 (physics steps per environment step), got {frame_skip!r}"
            )
        if not (_is_int(episode_steps) and episode_steps >= 1):
            raise ValueError(f"episode_steps must be an integer >= 1, got {episode_steps!r}")
        if action_mode not in ACTION_MODES:
            raise ValueError(f"action_mode must be one of {', '.join(ACTION_MODES)}, got {action_mode!r}")
        if not (reward == "eq5" or callable(reward)):
            raise ValueError(f"reward must be 'eq5' or a function of the environment, got {reward!r}")
        if max_tilt is not None and not (isinstance(max_tilt, (int, float)) and 0 < max_tilt <= 180):
            raise ValueError(f"max_tilt must be an angle in (0, 180] degrees or None, got {max_tilt!r}")
        self.render_mode = None
        self.frame_skip, self.episode_steps = int(frame_skip), int(episode_steps)
        self.action_mode, self.max_tilt = action_mode, None if max_tilt is None else float(max_tilt)
        self._reward_fn = None if reward == "eq5" else reward

        if isinstance(robot, _core.Model):
            if robot_params:
                raise ValueError("robot_params applies to a generated robot given by name, not to a Model")
            model = robot
        else:
            model = load(robot, **(robot_params or {}))
        self.robot = model.source if isinstance(robot, _core.Model) else str(robot)
        # the agent drives every joint: no controller processes, and reset() switches off the modules'
        # built-in behaviours (in the world: the Model stays as it was given)
        self.sim = Simulation(model, controllers=False)
        self._behaving = [i for i, m in enumerate(model.modules) if m.behaviour]
        self.supervisor: Optional[RewardSupervisor] = None
        self.step_start: Optional[np.ndarray] = None
        self.control_period = self.frame_skip * self.sim.dt

        world = self.sim.world
        # (module, joint, action mode, range or None)
        self._joints: List[Tuple[int, int, str, Optional[Tuple[float, float]]]] = []
        for m in range(world.num_modules()):
            kind = world.module_kind(m)
            for j in range(world.num_joints(m)):
                mode = action_mode
                if mode == "auto":
                    mode = "velocity" if kind == _core.ModuleKind.atron else "position"
                self._joints.append((m, j, mode, world.joint_range(m, j)))
        if not self._joints:
            raise ValueError(f"{self.robot}: the robot has no joints to act with")
        names = [world.module_name(m) for m in range(world.num_modules())]
        self.joint_names = [names[m] if world.num_joints(m) == 1 else f"{names[m]}.{j}" for m, j, _, _ in self._joints]
        nm = world.num_modules()
        self._connectors = [(m, c) for m in range(nm) for c in range(world.num_connectors(m))]
        self.observation_names = (
            [f"angle:{n}" for n in self.joint_names]
            + [f"tilt:{names[m]}.{a}" for m in range(nm) for a in "xyz"]
            + [f"connector:{names[m]}.{c}" for m, c in self._connectors]
        )
        nj, nc = len(self._joints), len(self._connectors)
        low = np.concatenate([np.full(nj, -np.pi), np.full(3 * nm, -1.0), np.zeros(nc)]).astype(np.float32)
        high = np.concatenate([np.full(nj, np.pi), np.full(3 * nm, 1.0), np.ones(nc)]).astype(np.float32)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(nj,), dtype=np.float32)
        self._steps = 0
        self._needs_reset = True

    # ---- the Gymnasium API ------------------------------------------------------------------

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Rebuild the robot's initial state. The world's seed is `seed` if given, else drawn from the
        environment's generator (itself seeded by the last reset with a seed): the same seed and the same
        actions give the same observations, bit for bit."""
        if options:
            raise ValueError(f"reset() takes no options, got {sorted(options)}")
        if seed is not None and not (_is_int(seed) and 0 <= seed < 2**63):
            raise ValueError(f"seed must be an integer in [0, 2^63) or None, got {seed!r}")
        super().reset(seed=None if seed is None else int(seed))
        world_seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**63 - 1))
        self.sim.reset(world_seed)
        for m in self._behaving:
            self.sim.world.set_behaviour(m, "")
        # the robot's tilt costs as much as the rest of the observation: only measured for max_tilt
        self.supervisor = RewardSupervisor(
            self.sim, self.control_period, mode="none", track_tilt=self.max_tilt is not None
        )
        self.step_start = self.supervisor.last
        self._steps = 0
        self._needs_reset = False
        return self._observation(), self._info(velocity=0.0)

    def step(self, action):
        if self._needs_reset:
            raise RuntimeError("call reset() before step(), and again after an episode ends (terminated or truncated)")
        self._command(self._check_action(action))
        self.sim.step(self.frame_skip)
        self._steps += 1
        self.step_start = self.supervisor.last  # the centre of mass (x, y) where the step began
        velocity = self.supervisor(self.sim)
        reward = velocity if self._reward_fn is None else float(self._reward_fn(self))
        if not math.isfinite(reward):
            raise ValueError(f"the reward function returned {reward!r}, not a finite number")
        terminated = self.max_tilt is not None and self.supervisor.tilts[-1] > self.max_tilt
        truncated = not terminated and self._steps >= self.episode_steps
        self._needs_reset = terminated or truncated
        return self._observation(), reward, terminated, truncated, self._info(velocity=velocity)

    def close(self) -> None:
        self.sim.close()

    # ---- helpers ------------------------------------------------------------------------------

    def _check_action(self, action) -> List[float]:
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError) as e:
            raise TypeError(
                f"action must be numbers, one per joint ({len(self._joints)}: "
                f"{', '.join(self.joint_names)}), got {action!r}"
            ) from e
        if a.shape != self.action_space.shape:
            raise ValueError(
                f"action must have shape {self.action_space.shape}, one value in [-1, 1] per "
                f"joint ({', '.join(self.joint_names)}), got shape {a.shape}"
            )
        bad = [self.joint_names[i] for i in np.flatnonzero(~np.isfinite(a))]
        if bad:
            raise ValueError(f"action is not finite (NaN or infinite) for {', '.join(bad)}: {a.tolist()}")
        # like most environments with a Box action space: values beyond [-1, 1] are clipped
        return np.clip(a, -1.0, 1.0).tolist()

    def _command(self, action: List[float]) -> None:
        """Command every joint: a velocity (a fraction of its maximum speed) or a target angle (-1 to 1
        across a limited joint's range, -pi to pi for an unlimited one)."""
        world = self.sim.world
        for value, (m, j, mode, rng) in zip(action, self._joints):
            if mode == "velocity":
                world.rotate_continuous(m, value, j)
            elif rng is None:
                world.rotate_to(m, value * math.pi, _core.Direction.shortest, j)
            else:
                lo, hi = rng
                world.rotate_to(m, 0.5 * (lo + hi) + value * 0.5 * (hi - lo), _core.Direction.shortest, j)

    def _observation(self) -> np.ndarray:
        world = self.sim.world
        angles = [world.joint_angle(m, j) for m, j, _, _ in self._joints]
        tilts = [t / 90.0 for m in range(world.num_modules()) for t in world.tilt(m)]
        connectors = [CONNECTOR_CODE[world.connector_state(m, c)] for m, c in self._connectors]
        obs = np.array(angles + tilts + connectors, dtype=np.float32)
        return np.clip(obs, self.observation_space.low, self.observation_space.high)

    def _info(self, velocity: float) -> dict:
        info = {"time": self.sim.time, "center_of_mass": self.sim.center_of_mass, "velocity": velocity}
        if self.max_tilt is not None:
            tilts = self.supervisor.tilts
            info["tilt"] = tilts[-1] if tilts else 0.0
        return info
