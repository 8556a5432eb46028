# SPDX-License-Identifier: MIT
import os
import subprocess
import sys
from pathlib import Path

import pytest

DATA = Path(__file__).resolve().parents[1] / "data"
# the controllers that test the host's fault handling (crash, hang, garbage): test sources, not bundled
FAULTY = Path(__file__).resolve().parents[1] / "controllers" / "faulty"


def faulty(name: str) -> str:
    """A fault-handling test controller's source, as a description's controller attribute names it (ussr
    compiles it against the installed SDK, once)."""
    return str(FAULTY / f"{name}.c")


def faulty_program(name: str) -> Path:
    """A fault-handling test controller compiled against the installed SDK: its executable."""
    from ussr.controllers import compile_controller

    return compile_controller(FAULTY / f"{name}.c")


@pytest.fixture
def data_dir() -> Path:
    return DATA


def run_cli(*args: str, cwd=None, env=None) -> subprocess.CompletedProcess:
    """Run the installed CLI (python -m ussr.cli) in a subprocess, with `env` added to the environment."""
    env = dict(os.environ, PYTHONWARNINGS="error", **(env or {}))
    return subprocess.run(
        [sys.executable, "-m", "ussr.cli", *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=300
    )


def robot_xml(modules: str, world: str = "", robot: str = "", run: str = "") -> str:
    return f'<ussr version="1"><world {world}/>{run}<robot {robot}>{modules}</robot></ussr>'


def one_robot(sim) -> bool:
    """True if the latched connections join every module into one robot."""
    n = len(sim.modules)
    adj = {i: set() for i in range(n)}
    for c in sim.world.connections():
        adj[c.module_a].add(c.module_b)
        adj[c.module_b].add(c.module_a)
    seen, todo = {0}, [0]
    while todo:
        for j in adj[todo.pop()] - seen:
            seen.add(j)
            todo.append(j)
    return len(seen) == n


def sigint_default() -> None:
    """preexec_fn for a child the test interrupts with SIGINT: a shell ignores SIGINT in commands it
    starts in the background (pytest run with `&`), and the child would inherit that."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)
