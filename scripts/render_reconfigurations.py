# SPDX-License-Identifier: MIT
"""The reconfiguration videos of docs/robots.md: the eight into the car (eight2car), and the crawler
into the quadrupedal (the learner's reconf script, its learning held at HomeStop), recorded and
rendered with `ussr render` at 10x speed into docs/images/robots/. Needs chromium and ffmpeg (setup.sh).
Run: .venv/bin/python scripts/render_reconfigurations.py"""

import subprocess
import sys
import tempfile
from pathlib import Path

import ussr
from ussr.experiments import reconfiguration

OUT = Path(__file__).resolve().parents[1] / "docs" / "images" / "robots"
USSR = [sys.executable, "-m", "ussr.cli"]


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


def render(rec: Path, name: str) -> None:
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


with tempfile.TemporaryDirectory() as tmp:
    for name, model, seconds in (("eight-to-car", "eight", 230.0), ("crawler-to-quadruped", crawler_model(), 80.0)):
        rec = Path(tmp) / f"{name}.rec"
        with ussr.Simulation(model, seed=1, record=str(rec)) as sim:
            sim.run(seconds)
        render(rec, name)
        print(OUT / f"{name}.mp4")
