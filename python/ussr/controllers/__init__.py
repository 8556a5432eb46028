# SPDX-License-Identifier: MIT
"""Controller programs: find a bundled controller, an executable, or compile a ``.c`` file (cached).

A module's ``controller`` attribute names one of:

- a bundled controller by name (``car``, ``walker``, ``snake``, ...), installed in ``bin/`` here;
- a path to an executable built against the SDK;
- a path to a ``.py`` file: a Python controller (``ussr.controller``), run by the interpreter that runs
  the simulator (``sys.executable``), so ``ussr.controller`` is importable;
- a path to a ``.c`` file, compiled with the host C compiler against the installed SDK and cached
  under ``$XDG_CACHE_HOME/ussr/controllers`` (``~/.cache`` by default), keyed by the source, the SDK
  and the compiler, so an edit recompiles and nothing else does;
- ``fil:`` and one of the above (a bundled name, a ``.c`` file, or an AVR ``.elf``): the controller's
  ATmega128 firmware on a simulated MCU, firmware in the loop (``ussr.firmware.fil``).

Relative paths are relative to the description file's directory.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Optional

from .._core import ControllerError
from ..toolchain import HOST_CFLAGS, SDK_DIR, host_compiler

BIN_DIR = Path(__file__).resolve().parent / "bin"

__all__ = [
    "BIN_DIR",
    "SDK_DIR",
    "bundled_controllers",
    "compile_controller",
    "controller_command",
    "python_controller",
    "resolve_controller",
]


def bundled_controllers() -> dict[str, Path]:
    """Names and paths of the controllers shipped with ussr."""
    if not BIN_DIR.is_dir():
        return {}
    return {p.name: p for p in sorted(BIN_DIR.iterdir()) if p.is_file() and os.access(p, os.X_OK)}


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "ussr" / "controllers"


def compile_controller(source: Path, cache: Optional[Path] = None) -> Path:
    """Compile a controller source against the SDK (once per source, SDK and compiler); return the executable."""
    source = Path(source)
    if not source.is_file():
        raise ControllerError(f"controller source {source}: no such file")
    lib = SDK_DIR / "lib" / "libussr_controller_host.a"
    include = SDK_DIR / "include"
    if not lib.is_file():
        raise ControllerError(f"the controller SDK is not installed ({lib} is missing); reinstall ussr")
    cc = host_compiler()
    flags = list(HOST_CFLAGS)
    key = hashlib.sha256()
    key.update(source.read_bytes())
    key.update(lib.read_bytes())
    for h in sorted(include.rglob("*.h")):
        key.update(h.read_bytes())
    key.update(" ".join([cc, *flags]).encode())
    key.update(subprocess.run([cc, "--version"], capture_output=True).stdout)
    out_dir = (cache or _cache_dir()) / key.hexdigest()[:24]
    exe = out_dir / source.stem
    if exe.is_file():
        return exe
    out_dir.mkdir(parents=True, exist_ok=True)
    # build beside the target, then rename: a concurrent run never sees half an executable
    fd, tmp = tempfile.mkstemp(dir=out_dir, prefix=source.stem + ".")
    os.close(fd)
    cmd = [cc, *flags, str(source), f"-I{include}", f"-L{lib.parent}", "-lussr_controller_host", "-o", tmp]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        os.unlink(tmp)
        raise ControllerError(f"cannot compile controller {source}:\n{proc.stderr.strip()}")
    os.replace(tmp, exe)
    return exe


def python_controller(path: Path) -> Path:
    """Check a Python controller's file: it must exist and compile (a syntax error shows here, before the run)."""
    if not path.is_file():
        raise ControllerError(f"Python controller {path}: no such file")
    try:
        source = path.read_bytes()
        compile(source, str(path), "exec", dont_inherit=True)
    except SyntaxError as e:
        where = f"{e.filename}:{e.lineno}" if e.lineno else str(path)
        raise ControllerError(f"Python controller {where}: {type(e).__name__}: {e.msg}") from None
    except (OSError, ValueError) as e:
        raise ControllerError(f"Python controller {path}: cannot read it: {e}") from None
    return path.resolve()


def resolve_controller(program: str, base_dir: str | os.PathLike = ".") -> Path:
    """Turn a description's controller program (bundled name, executable, .c or .py path) into its file."""
    bundled = bundled_controllers()
    looks_like_path = "/" in program or program.endswith((".c", ".py")) or program not in bundled
    if not looks_like_path:
        return bundled[program]
    path = Path(program)
    if not path.is_absolute():
        path = Path(base_dir) / path
    if program.endswith(".c"):
        return compile_controller(path)
    if program.endswith(".py"):
        return python_controller(path)
    if path.is_file():
        if not os.access(path, os.X_OK):
            raise ControllerError(f"controller {path} is not executable")
        return path.resolve()
    known = ", ".join(bundled) or "none installed"
    raise ControllerError(
        f"controller '{program}': not a bundled controller ({known}), and no executable, .c or .py file at {path}"
    )


def controller_command(program: str, base_dir: str | os.PathLike = ".", step: float = 0.005) -> list:
    """The command line of a description's controller program: its executable; for a ``.py`` file this
    interpreter and the file (its arguments come in WELCOME, as for every controller, not on the command
    line); for ``fil:...`` the firmware-in-the-loop bridge with the firmware (step: the physics step [s],
    its turn budget)."""
    if program.startswith("fil:"):
        from ..firmware.fil import fil_command  # cross-compiles: only when asked for

        return fil_command(program[4:], base_dir, step)
    path = resolve_controller(program, base_dir)
    if program.endswith(".py"):
        return [sys.executable, str(path)]
    return [str(path)]
