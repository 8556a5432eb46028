# SPDX-License-Identifier: MIT
"""ussr.gym: robots as Gymnasium environments (docs/gym.md). Needs the ``gym`` extra
(``pip install 'ussr[gym]'``, which brings gymnasium).

Importing this module registers ``ussr/Robot-v0``::

    import gymnasium
    import ussr.gym  # noqa: F401  (registers the environment)

    env = gymnasium.make("ussr/Robot-v0", robot="two-wheeler")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

or use the class, ``ussr.gym.UssrEnv("two-wheeler")``, and ``ussr.gym.make_vec("two-wheeler", 2)`` for
environments in worker processes.
"""

from __future__ import annotations

try:
    import gymnasium
except ImportError as e:  # pragma: no cover - the extra is installed wherever the tests run
    raise ImportError("ussr.gym needs gymnasium: pip install 'ussr[gym]' (or pip install gymnasium)") from e

from .env import ACTION_MODES, UssrEnv

ENV_ID = "ussr/Robot-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="ussr.gym.env:UssrEnv")


def make_vec(robot="two-wheeler", num_envs: int = 2, *, asynchronous: bool = True, context=None, **kwargs):
    """`num_envs` copies of UssrEnv(robot, **kwargs) as one vector environment: each in its own worker
    process (gymnasium.vector.AsyncVectorEnv, `context` the multiprocessing start method, default the
    platform's), or all in this process (SyncVectorEnv) if not `asynchronous`. Reset it with
    ``reset(seed=s)``: environment i gets seed s + i."""
    from functools import partial

    if not (isinstance(num_envs, int) and not isinstance(num_envs, bool) and num_envs >= 1):
        raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
    # build one here first: a bad argument is reported in this process, not as a worker's traceback
    UssrEnv(robot, **kwargs).close()
    fns = [partial(UssrEnv, robot, **kwargs) for _ in range(num_envs)]
    if asynchronous:
        return gymnasium.vector.AsyncVectorEnv(fns, context=context)
    return gymnasium.vector.SyncVectorEnv(fns)


__all__ = ["ACTION_MODES", "ENV_ID", "UssrEnv", "make_vec"]
