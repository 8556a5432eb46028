# SPDX-License-Identifier: MIT
"""The installed controller SDK and the host C compiler: what both ``ussr.controllers`` (controllers
built for the host) and ``ussr.firmware`` (controllers built for an MCU) need, below both."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from .errors import ControllerError

#: The SDK in the installed package: include/, lib/ (the host library), src/ and backends/ (MCU builds).
SDK_DIR = Path(__file__).resolve().parent / "sdk"
#: Flags for controllers compiled for the host.
HOST_CFLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra")


def host_compiler() -> str:
    """The host C compiler ($CC, else cc); a ControllerError if it is not on PATH."""
    cc = os.environ.get("CC", "cc")
    if shutil.which(cc) is None:
        raise ControllerError(f"no C compiler '{cc}' on PATH to build controllers (set CC or install gcc)")
    return cc
