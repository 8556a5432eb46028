# SPDX-License-Identifier: MIT
"""Firmware in the loop: a module's controller runs as its ATmega128 firmware on a simulated MCU.

A description selects it with ``controller="fil:PROGRAM args..."``, PROGRAM being a bundled
controller (``fil:learner``), a ``.c`` file (compiled for the atmega128 with the link transport and
cached) or a ready AVR ``.elf``. The simulator then starts ``ussr-fil`` (cpp/fil) instead of a host
process: the bridge runs the firmware under simavr, one MCU per module, relays protocol v1 between
its link UART and the simulator's socket, and ties the MCU's cycles to simulated time (see
docs/firmware.md). Two environment variables reach every bridge of a run:

- ``USSR_FIL_STATS=DIR``: each bridge writes ``DIR/module-<index>.json`` at exit (turns, cycles,
  overruns, stack peak); ``read_stats(DIR)`` collects them.
- ``USSR_FIL_TRACE=1``: one line per turn on stderr (cycles, physics steps, link bytes).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from ..errors import ControllerError
from .build import cached_firmware, find_source, targets

BRIDGE = Path(__file__).resolve().parent / "bin" / "ussr-fil"
FIL_TARGET = "atmega128"

__all__ = ["BRIDGE", "fil_command", "read_stats"]


def bridge() -> Path:
    """The installed ussr-fil, or a ControllerError saying why there is none."""
    if not BRIDGE.is_file():
        raise ControllerError(
            "firmware in the loop needs ussr-fil, which this installation lacks: it was "
            "built without libsimavr (Debian: libsimavr-dev libelf-dev, then reinstall)"
        )
    return BRIDGE


def fil_command(program: str, base_dir: str | os.PathLike = ".", step: float = 0.005) -> list:
    """The command that runs ``fil:PROGRAM``: the bridge, its options and the firmware ELF.

    Args:
        program: a bundled controller, a .c file or an AVR .elf (relative to base_dir).
        base_dir: the description's directory.
        step: the simulator's physics step [s], the MCU time one turn may take before it overruns.
    """
    exe = bridge()
    if not program:
        raise ControllerError("'fil:' needs a program: a bundled controller, a .c file or an AVR .elf")
    if program.endswith(".elf"):
        elf = Path(program) if Path(program).is_absolute() else Path(base_dir) / program
        if not elf.is_file():
            raise ControllerError(f"firmware {elf}: no such file")
        head = elf.read_bytes()[:20]
        if head[:4] != b"\x7fELF" or len(head) < 20 or int.from_bytes(head[18:20], "little") != 83:  # EM_AVR
            raise ControllerError(f"firmware {elf} is not an AVR ELF file (build it for the {FIL_TARGET})")
    else:
        elf = cached_firmware(find_source(program, base_dir), FIL_TARGET)
    clock = targets()[FIL_TARGET].clock_hz
    return [str(exe), "--mcu", FIL_TARGET, "--clock", str(clock), "--step-ms", f"{step * 1000.0:g}", str(elf)]


def read_stats(directory: str | os.PathLike) -> dict:
    """The statistics the bridges of a run wrote to USSR_FIL_STATS=directory, by module index."""
    out = {}
    for path in sorted(Path(directory).glob("module-*.json")):
        s = json.loads(path.read_text())
        out[s["module"]] = s
    return out
