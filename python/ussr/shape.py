# SPDX-License-Identifier: MIT
"""Is a robot in the shape a description gives? For self-reconfiguration: compare the modules'
latches and positions now with those a target description assembles into.

Modules are matched by name. The connections must be the same (module and connector on both
sides); the positions are compared after the best rigid motion of the whole robot onto the target
(Kabsch), so where the robot has walked to and which way it faces do not count.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ShapeDifference", "compare"]


@dataclass(frozen=True)
class ShapeDifference:
    missing: frozenset  # connections of the target that are not closed now
    extra: frozenset  # connections closed now that the target does not have
    position_error: float  # the largest distance of a module centre from its target place [m]

    def matches(self, tolerance: float = 0.01) -> bool:
        """Same connections, and every module within `tolerance` [m] of its place."""
        return not self.missing and not self.extra and self.position_error <= tolerance

    def __str__(self) -> str:
        def fmt(cs):
            return ", ".join(sorted(" - ".join(f"{m}:{c}" for m, c in sorted(pair)) for pair in cs)) or "none"

        return (
            f"missing connections: {fmt(self.missing)}; extra connections: {fmt(self.extra)}; "
            f"largest position error: {self.position_error * 1000:.1f} mm"
        )


def _connections(world, names) -> frozenset:
    return frozenset(
        frozenset(((names[c.module_a], c.connector_a), (names[c.module_b], c.connector_b))) for c in world.connections()
    )


def _rigid_residual(now: np.ndarray, target: np.ndarray) -> float:
    """The largest distance between target and now, after the rigid motion of now that fits best."""
    a, b = now - now.mean(axis=0), target - target.mean(axis=0)
    u, _, vt = np.linalg.svd(a.T @ b)
    d = np.sign(np.linalg.det(u @ vt))  # a rotation, not a reflection
    r = u @ np.diag([1.0, 1.0, d]) @ vt
    return float(np.max(np.linalg.norm(a @ r - b, axis=1)))


def compare(sim, target) -> ShapeDifference:
    """How the robot of `sim` (a ussr.Simulation) differs from the shape of `target` (a description
    name, path, or Model, as ussr.Simulation takes it), as assembled at its start."""
    from .sim import Simulation

    with Simulation(target, controllers=False) as goal:
        goal_names = [m.name for m in goal.modules]
        goal_conn = _connections(goal.world, goal_names)
        goal_pos = {n: np.asarray(goal.module(n).position, dtype=float) for n in goal_names}
    names = [m.name for m in sim.modules]
    if sorted(names) != sorted(goal_names):
        raise ValueError(
            f"the robot's modules ({', '.join(sorted(names))}) are not the target's ({', '.join(sorted(goal_names))})"
        )
    conn = _connections(sim.world, names)
    now = np.array([sim.module(n).position for n in names], dtype=float)
    want = np.array([goal_pos[n] for n in names])
    return ShapeDifference(goal_conn - conn, conn - goal_conn, _rigid_residual(now, want))
