# SPDX-License-Identifier: MIT
"""The bundled quadruped with its legs driven three ways, for side-by-side benchmarks.

- ``behaviour``: built-in spin behaviours, no controller processes;
- ``sleeping``: 8 ``car`` controller processes that command the same spin and then sleep 5 s at a time;
- ``awake``: the same controllers waking every 10 ms of simulated time.

All three drive the same motion (legs spinning at full speed, body holding), so their trajectories
are identical and only the cost differs.
"""

from __future__ import annotations

import ussr

SPIN = {"leg_fl": 1, "leg_fr": -1, "leg_bl": 1, "leg_br": -1}


def quadruped(drive: str) -> ussr.Model:
    model = ussr.load("quadruped.xml")
    modules = list(model.modules)
    for m in modules:
        speed = SPIN.get(m.name, 0)
        if drive == "behaviour":
            m.controller, m.controller_args = "", ""
            m.behaviour = f"spin {speed}" if speed else ""
        else:
            wake = {"sleeping": 5000, "awake": 10}[drive]
            m.controller, m.controller_args = "car", f"speed={speed} wake_ms={wake}"
            m.behaviour = ""
    model.modules = modules
    return model
