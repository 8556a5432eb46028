# SPDX-License-Identifier: MIT
"""The videos of docs/robots.md, recorded with their controllers and rendered with `ussr render` at 10x
speed into docs/images/robots/: the reconfigurations (the eight into the car by eight2car; the crawler
into the quadrupedal by the learner's reconf script, its learning held at HomeStop) and the terrain
(the quadruped up its slope, the snake over its steps). Needs chromium and ffmpeg (setup.sh).
Run: .venv/bin/python scripts/render_videos.py [NAME ...]   (default: every video)"""

import subprocess
import sys
import tempfile
from pathlib import Path

import ussr
from ussr.experiments import reconfiguration

OUT = Path(__file__).resolve().parents[1] / "docs" / "images" / "robots"
USSR = [sys.executable, "-m", "ussr.cli"]
RENDER = ["--speed", "10", "--fps", "10", "--size", "480x320", "--no-progress"]


def crawler_model():
    model = ussr.load("crawler")
    modules = list(model.modules)
    for m in modules:
        m.controller = "learner"
        m.controller_args = (
            f"strategy=normal alpha=0 epsilon=0 q0=1,0,0 reconf={reconfiguration.script()} reconf_at=1000"
        )
    model.modules = modules
    return model


# name: (what to simulate: a bundled robot's name or a function making the Model, simulated seconds)
VIDEOS = {
    "eight-to-car": ("eight", 230.0),
    "crawler-to-quadruped": (crawler_model, 80.0),
    "quadruped-slope": ("quadruped-slope", 60.0),
    "snake-steps": ("snake-steps", 20.0),
}

names = sys.argv[1:] or list(VIDEOS)
unknown = [n for n in names if n not in VIDEOS]
if unknown:
    sys.exit(f"render_videos: unknown video {unknown[0]!r} (known: {', '.join(VIDEOS)})")
with tempfile.TemporaryDirectory() as tmp:
    for name in names:
        robot, seconds = VIDEOS[name]
        rec = Path(tmp) / f"{name}.rec"
        with ussr.Simulation(robot() if callable(robot) else robot, seed=1, record=str(rec)) as sim:
            sim.run(seconds)
        subprocess.run([*USSR, "render", str(rec), "--mp4", str(OUT / f"{name}.mp4"), *RENDER], check=True)
        print(OUT / f"{name}.mp4")
