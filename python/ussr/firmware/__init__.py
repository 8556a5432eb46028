# SPDX-License-Identifier: MIT
"""Controllers as microcontroller firmware: cross-compilation for the ATRON's ATmega128 and a
generic Cortex-M3 (``build_firmware``, ``ussr compile-controller``), and firmware in the loop
(``fil:`` controllers, run on simulated MCUs by ``ussr-fil``). See docs/firmware.md.
"""

from .build import TRANSPORTS, Firmware, Target, build_firmware, cached_firmware, find_source, targets
from .fil import BRIDGE, fil_command, read_stats

__all__ = [
    "BRIDGE",
    "TRANSPORTS",
    "Firmware",
    "Target",
    "build_firmware",
    "cached_firmware",
    "fil_command",
    "find_source",
    "read_stats",
    "targets",
]
