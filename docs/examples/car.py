# SPDX-License-Identifier: MIT
"""car: a wheel module spins its joint continuously; a module with speed=0 holds its joint.
The Python twin of the bundled car.c (cpp/controllers/bundled/car.c), call for call.
Arguments: speed=F (fraction of the maximum speed, -1..1, default 1), start_ms=N (wait before
driving [ms], default 0), wake_ms=N (how long each sleep lasts [ms], default 1000)."""

import sys

from ussr.controller import OK, arg_float, arg_int, atron, delay, init

if init() != OK:
    sys.exit(2)
speed = min(1.0, max(-1.0, arg_float("speed", 1.0)))
start_ms = arg_int("start_ms", 0)
# hold until the start (for ever if not a wheel), then spin
if speed == 0.0 or start_ms > 0:
    atron.stop()
if start_ms > 0:
    delay(start_ms)
if speed != 0.0:
    atron.rotate_continuous(speed)
# nothing more to decide: sleep, waking every wake_ms
wake = arg_int("wake_ms", 1000) & 0xFFFFFFFF or 1
while True:
    delay(wake)
