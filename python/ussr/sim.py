# SPDX-License-Identifier: MIT
"""The Pythonic simulation API: ``Simulation`` and per-module handles over ``_core.World``."""

from __future__ import annotations

import os
from typing import Callable, Optional, Union

import numpy as np

from . import _core
from .robots import load

Description = Union[str, "os.PathLike[str]", _core.Model]

_DIRECTIONS = {"shortest": _core.Direction.shortest, "positive": _core.Direction.positive,
               "negative": _core.Direction.negative}


class ModuleHandle:
    """One module of a running simulation, addressed by index (stable for the simulation's life)."""

    def __init__(self, world: _core.World, index: int):
        self._world = world
        self.index = index
        self.name = world.module_name(index)

    def __repr__(self) -> str:
        return f"ModuleHandle({self.index}, {self.name!r})"

    @property
    def pose(self) -> _core.Pose:
        """Pose of the module centre (orientation of its north half)."""
        return self._world.module_pose(self.index)

    @property
    def position(self) -> np.ndarray:
        """Module centre [m]."""
        return np.asarray(self._world.module_pose(self.index).pos)

    @property
    def joint_angle(self) -> float:
        """Centre-joint angle [rad], in (-pi, pi]."""
        return self._world.joint_angle(self.index)

    @property
    def joint_speed(self) -> float:
        """Centre-joint speed [rad/s]."""
        return self._world.joint_speed(self.index)

    @property
    def tilt(self) -> np.ndarray:
        """Tilt of the north half's x, y, z axes above the horizontal [deg]."""
        return np.asarray(self._world.tilt(self.index))

    @property
    def is_rotating(self) -> bool:
        return self._world.is_rotating(self.index)

    def rotate_to(self, angle: float, direction: str = "shortest") -> None:
        """Turn the centre joint to an angle [rad] (shortest, positive or negative way), then hold."""
        if direction not in _DIRECTIONS:
            raise ValueError(f"direction must be one of {sorted(_DIRECTIONS)}, got {direction!r}")
        self._world.rotate_to(self.index, angle, _DIRECTIONS[direction])

    def rotate_continuous(self, speed: float) -> None:
        """Rotate at a fraction of the maximum speed, in [-1, 1]."""
        self._world.rotate_continuous(self.index, speed)

    def stop(self) -> None:
        """Stop and hold the joint."""
        self._world.stop(self.index)

    def connect(self, connector: int) -> bool:
        """Start closing a male connector's latch; False if it cannot."""
        return self._world.connect(self.index, connector)

    def disconnect(self, connector: int) -> bool:
        """Start opening a male connector's latch; False if it cannot."""
        return self._world.disconnect(self.index, connector)

    def is_connected(self, connector: int) -> bool:
        return self._world.is_connected(self.index, connector)

    def connector_state(self, connector: int) -> _core.ConnectorState:
        return self._world.connector_state(self.index, connector)


class Simulation:
    """A world built from a description (file, bundled robot name or Model), stepped in simulated time.

    Example:
        >>> with Simulation("quadruped.xml", seed=1) as sim:
        ...     sim.run(5.0)
        ...     print(sim.center_of_mass)
    """

    def __init__(self, description: Description, seed: Optional[int] = None):
        self.model = description if isinstance(description, _core.Model) else load(description)
        self.world = _core.World(self.model, self.model.seed if seed is None else int(seed))
        self.modules = [ModuleHandle(self.world, i) for i in range(self.world.num_modules())]

    def __enter__(self) -> "Simulation":
        return self

    def __exit__(self, *exc) -> None:
        return None

    def __repr__(self) -> str:
        return f"Simulation({len(self.modules)} modules, t={self.time:.3f} s)"

    @property
    def time(self) -> float:
        """Simulated time since reset [s]."""
        return self.world.time

    @property
    def dt(self) -> float:
        return self.world.dt

    @property
    def seed(self) -> int:
        return self.world.seed

    def module(self, name: str) -> ModuleHandle:
        """The module with this name; raises IndexError if there is none."""
        return self.modules[self.world.module_index(name)]

    def step(self, n: int = 1) -> None:
        """Advance n physics steps."""
        self.world.step(n)

    def run(self, duration: float, progress: Optional[Callable[[float, float], None]] = None,
            chunk: float = 0.5) -> None:
        """Advance by duration [s] of simulated time, calling progress(t, end) after each chunk [s]."""
        if duration < 0:
            raise ValueError(f"duration must be non-negative, got {duration}")
        steps = int(round(duration / self.dt))
        per_chunk = max(1, int(round(chunk / self.dt)))
        end = self.time + steps * self.dt
        while steps > 0:
            n = min(per_chunk, steps)
            self.world.step(n)
            steps -= n
            if progress is not None:
                progress(self.time, end)

    def reset(self, seed: Optional[int] = None) -> None:
        """Rebuild the initial state (same seed unless given)."""
        self.world.reset(self.world.seed if seed is None else int(seed))

    @property
    def center_of_mass(self) -> np.ndarray:
        """Mass-weighted centre of all modules [m]."""
        return np.asarray(self.world.center_of_mass())

    @property
    def part_positions(self) -> np.ndarray:
        """Read-only view [parts x 3] of part positions [m], refreshed after every step."""
        return self.world.part_positions

    @property
    def part_quaternions(self) -> np.ndarray:
        """Read-only view [parts x 4] of part orientations (w, x, y, z)."""
        return self.world.part_quaternions

    @property
    def module_positions(self) -> np.ndarray:
        """Read-only view [modules x 3] of module centres [m]."""
        return self.world.module_positions

    @property
    def joint_angles(self) -> np.ndarray:
        """Read-only view [joints] of joint angles [rad]."""
        return self.world.joint_angles

    def state_hash(self) -> int:
        """Hash of the full dynamic state (for determinism checks)."""
        return self.world.state_hash()
