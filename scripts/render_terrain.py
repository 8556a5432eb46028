# SPDX-License-Identifier: MIT
"""The terrain videos of docs/robots.md: the quadruped walking up its slope (quadruped-slope, 60 s) and
the snake wriggling over its steps (snake-steps, 20 s), recorded with their controllers and rendered
with `ussr render` at 10x speed into docs/images/robots/. Needs chromium and ffmpeg (setup.sh).
Run: .venv/bin/python scripts/render_terrain.py"""

import subprocess
import sys
import tempfile
from pathlib import Path

import ussr

OUT = Path(__file__).resolve().parents[1] / "docs" / "images" / "robots"
USSR = [sys.executable, "-m", "ussr.cli"]

with tempfile.TemporaryDirectory() as tmp:
    for name, seconds in (("quadruped-slope", 60.0), ("snake-steps", 20.0)):
        rec = Path(tmp) / f"{name}.rec"
        with ussr.Simulation(name, seed=1, record=str(rec)) as sim:
            sim.run(seconds)
        subprocess.run(
            [
                *USSR,
                "render",
                str(rec),
                "--mp4",
                str(OUT / f"{name}.mp4"),
                "--speed",
                "10",
                "--fps",
                "10",
                "--size",
                "480x320",
                "--no-progress",
            ],
            check=True,
        )
        print(OUT / f"{name}.mp4")
