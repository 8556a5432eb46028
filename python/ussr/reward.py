# SPDX-License-Identifier: MIT
"""The paper's reward, Eq. 5: the velocity of the robot's centre of mass in the horizontal plane over
one period, R = |p(t+T) - p(t)| / T; and the supervisor that measures it every period (for the
learning trials of ussr.learning, which the experiments run, and the Gymnasium environment ussr.gym
alike).
"""

from __future__ import annotations

import math
import struct
from typing import Optional

import numpy as np

from .sim import Simulation


def rotation(q) -> np.ndarray:
    """The rotation matrix of a unit quaternion (w, x, y, z)."""
    w, x, y, z = (float(v) for v in q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def planar_velocity(before, after, period: float) -> float:
    """Eq. 5 of the paper, R = |p(t+T) - p(t)| / T: the speed [m/s] of a centre of mass that moved
    from `before` to `after` (x, y [m]) in the horizontal plane over `period` T [s]."""
    # on Python floats, not np.linalg.norm: numpy's norm rounds differently where it uses FMA, and
    # the reward must be bit-identical on every machine (the learners' choices depend on it)
    dx, dy = float(after[0] - before[0]), float(after[1] - before[1])
    return math.sqrt(dx * dx + dy * dy) / period


class RewardSupervisor:
    """Every period: the velocity of the centre of mass in the horizontal plane (Eq. 5), sent to every
    module by radio (or, in ``ir`` mode, into one module to spread over IR; in ``none`` mode to no
    module: the caller uses the returned reward, as the Gymnasium environment ussr.gym does)."""

    def __init__(self, sim: Simulation, period: float, mode: str = "radio", entry: int = 0, track_tilt: bool = True):
        self.sim, self.period, self.mode, self.entry = sim, period, mode, entry
        self.robot: Optional[list[int]] = None  # the modules that make the robot (None: all)
        self.last = self.center()
        # each module's up direction at the start, in its own frame: the robot's tilt is how far the
        # modules have turned away from it (a fall-over detector, Sect. 6.5)
        # (track_tilt False: none, for a caller that does not use it)
        world = getattr(sim, "world", None) if track_tilt else None  # tests pass stand-ins without a world
        self.ups = (
            None
            if world is None
            else [rotation(world.module_pose(m).rot).T @ (0.0, 0.0, 1.0) for m in range(world.num_modules())]
        )
        self.tilts: list[float] = []  # per iteration: the median over modules of that angle [deg]
        self.records: list[tuple[int, float, float]] = []  # (iteration, time, reward)
        self.paused = False

    def center(self) -> np.ndarray:
        """The robot's centre of mass in the horizontal plane [m]."""
        if self.robot is None:
            return np.asarray(self.sim.center_of_mass)[:2].copy()
        return np.asarray(self.sim.world.center_of_mass(self.robot))[:2].copy()

    def tilt(self) -> float:
        """The median over the robot's modules of the angle between each one's starting up
        direction and the vertical now [deg]: about 0 for a robot that only moves its joints, 90 on
        its side, 180 upside down."""
        w = self.sim.world
        modules = range(w.num_modules()) if self.robot is None else self.robot
        cos = [float(np.clip((rotation(w.module_pose(m).rot) @ self.ups[m])[2], -1.0, 1.0)) for m in modules]
        return float(np.degrees(np.arccos(np.median(cos))))

    def lose(self, modules: list[int]) -> None:
        """The robot loses these modules: each is told to detach itself (learner 'D'), and the reward
        follows the centre of mass of the rest from now on."""
        for m in modules:
            self.sim.send_to(m, b"D")
        self.robot = [m for m in range(self.sim.world.num_modules()) if m not in modules]
        self.last = self.center()

    def pause(self) -> None:
        """Stop learning: modules go home and hold, no rewards are sent (the robot may be moved)."""
        self.paused = True
        self.sim.broadcast(b"P")

    def resume(self) -> None:
        """Go on learning: each module restarts its iteration; the reward window starts now."""
        self.paused = False
        self.last = self.center()
        self.sim.broadcast(b"L")

    def __call__(self, sim: Simulation) -> Optional[float]:
        """Reward the period that ends now; returns the reward (None while paused)."""
        if self.paused:
            return None
        now = self.center()
        reward = planar_velocity(self.last, now, self.period)
        self.last = now
        k = len(self.records) + 1
        self.records.append((k, sim.time, reward))
        if self.ups is not None:
            self.tilts.append(self.tilt())
        recorder = getattr(sim, "recorder", None)  # a Simulation that records (tests pass stand-ins)
        if recorder is not None:
            recorder.reward(reward, k)
        if self.mode == "ir":
            sim.send_to(self.entry, b"S" + struct.pack("<BHf", 1, k & 0xFFFF, reward))
        elif self.mode != "none":
            sim.broadcast(b"R" + struct.pack("<Hf", k & 0xFFFF, reward))
        return reward
