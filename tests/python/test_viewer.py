# SPDX-License-Identifier: MIT
"""The replay page in real headless Chromium, and the pictures and videos made from it.

Needs chromium, ffmpeg and libjs-three (scripts/setup.sh installs them)."""

import io
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import ussr
from conftest import run_cli
from ussr.recording import load_recording
from ussr.viewer import Browser, Renderer, ViewerError, render_mp4, render_png, write_page


@pytest.fixture(scope="module")
def moving(tmp_path_factory):
    """A two-wheeler driving for 3 s (its controllers turn the wheels), recorded."""
    path = tmp_path_factory.mktemp("rec") / "tw.rec"
    with ussr.Simulation("two-wheeler", seed=1, record=path) as sim:
        sim.run(3.0)
    return path


def pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def atron_pixels(img: np.ndarray) -> tuple[float, float]:
    """Shares of the image in ATRON blue (north halves) and ATRON red (south halves)."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return float(np.mean((b > 120) & (b > r + 60) & (b > g + 40))), float(
        np.mean((r > 120) & (r > g + 70) & (r > b + 70))
    )


def test_page_loads_without_errors_and_draws_every_module(moving, tmp_path):
    page = write_page(load_recording(moving), tmp_path / "tw.html")
    assert "<script src" not in page.read_text()  # self-contained: nothing to fetch
    with Browser(640, 480) as b:
        b.open_viewer(page)
        for t in (0.0, 2.0):
            stats = b.evaluate(f"ussrViewer.seek({t})")
            assert stats["time"] == pytest.approx(t) and stats["frame"] == round(t * 25)
            assert stats["modules"] == 3 and stats["modulesInView"] == 3 and stats["parts"] == 6
            assert stats["connections"] == 2 and stats["triangles"] > 500
        info = b.evaluate("document.getElementById('info').textContent")
        assert "3 modules" in info and "frame 51 / 76" in info
        img = pixels(b.screenshot())
        assert img.shape == (480, 640, 3)
        blue, red = atron_pixels(img)
        assert blue > 0.002 and red > 0.002  # both halves of the modules are on screen
        b.evaluate("document.getElementById('play').click()")  # plays without errors
        b.evaluate("new Promise(r => setTimeout(r, 300))")
        assert b.evaluate("ussrViewer.stats().time") > 2.0
        assert b.errors == []


def test_the_page_shows_the_controllers_log_lines_at_their_times(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))  # nudge.c is compiled on first use
    example = Path(__file__).resolve().parents[2] / "docs" / "examples" / "nudge.xml"
    with ussr.Simulation(str(example), record=tmp_path / "n.rec") as sim:
        sim.run(3.0)
    page = write_page(load_recording(tmp_path / "n.rec"), tmp_path / "n.html")
    with Browser(640, 480) as b:
        b.open_viewer(page)
        b.evaluate("ussrViewer.seek(0)")
        assert b.evaluate("getComputedStyle(document.getElementById('log')).display") == "none"
        b.evaluate("ussrViewer.seek(1.7)")
        assert b.evaluate("document.getElementById('log').textContent").split("\n") == [
            "[0.01 s] b: follower: nudged, request 1",
            "[1.61 s] b: follower: turned to 90",
            "[1.62 s] a: leader: answered on connector 7",
        ]
        assert b.errors == []


def test_pictures_are_not_blank_and_show_the_motion(moving):
    with Renderer(load_recording(moving), 480, 320, label=False) as r:  # what ussr render --png uses
        a, b = pixels(r.frame(0.0)), pixels(r.frame(2.5))
    assert a.shape == b.shape == (320, 480, 3)
    for img in (a, b):
        assert len(np.unique(img.reshape(-1, 3), axis=0)) > 200  # a scene, not a flat colour
        assert min(atron_pixels(img)) > 0.002
    assert np.mean(np.any(a != b, axis=2)) > 0.01  # the wheels turned and the robot moved


def test_render_writes_a_picture_and_a_video(moving, tmp_path):
    png, mp4 = tmp_path / "tw.png", tmp_path / "tw.mp4"
    r = run_cli(
        "render",
        str(moving),
        "--png",
        str(png),
        "--time",
        "2",
        "--mp4",
        str(mp4),
        "--start",
        "1",
        "--end",
        "1.4",
        "--size",
        "320x240",
    )
    assert r.returncode == 0, r.stderr
    img = pixels(png.read_bytes())
    assert img.shape == (240, 320, 3) and min(atron_pixels(img)) > 0.002
    probe = subprocess.run(
        [
            "ffprobe",
            "-v",
            "error",
            "-count_frames",
            "-show_entries",
            "stream=codec_name,width,height,nb_read_frames",
            "-of",
            "json",
            str(mp4),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    stream = json.loads(probe.stdout)["streams"][0]
    assert (stream["codec_name"], stream["width"], stream["height"]) == ("h264", 320, 240)
    assert int(stream["nb_read_frames"]) == 11  # 1.0, 1.04, ..., 1.4 s


def test_view_and_render_accept_a_description(tmp_path):
    r = run_cli("view", "mtran-walker", "-o", str(tmp_path / "mt.html"))
    assert r.returncode == 0, r.stderr
    assert "replay of 8 modules, 1 frame (0.00 s)" in r.stdout
    assert (tmp_path / "mt.html").stat().st_size > 500_000  # three.js is inside


def test_missing_tools_and_bad_options_are_clear_errors(moving, tmp_path, monkeypatch):
    rec = load_recording(moving)
    cases = [
        ("USSR_CHROMIUM", "no-such-chromium", lambda: render_png(rec, tmp_path / "x.png"), "no such executable"),
        ("USSR_FFMPEG", "no-such-ffmpeg", lambda: render_mp4(rec, tmp_path / "x.mp4"), "apt-get install ffmpeg"),
        ("USSR_THREE_DIR", str(tmp_path), lambda: write_page(rec, tmp_path / "x.html"), "apt-get install libjs-three"),
        (
            None,
            None,
            lambda: render_png(rec, tmp_path / "x.png", t=9),
            r"--time 9 s is outside the recording \(0 to 3 s\)",
        ),
        (None, None, lambda: render_mp4(rec, tmp_path / "x.mp4", start=2, end=1), "must be after --start"),
        (None, None, lambda: Browser(10, 10), "at least 16 x 16"),
    ]
    for var, value, call, message in cases:
        with monkeypatch.context() as m:
            if var:
                m.setenv(var, value)
            with pytest.raises(ViewerError, match=message):
                call()
    r = run_cli("render", str(moving), cwd=tmp_path, env={"USSR_CHROMIUM": "no-such-chromium"})
    assert r.returncode == 2 and "--png OUT.png and/or --mp4 OUT.mp4" in r.stderr and "Traceback" not in r.stderr
    r = run_cli("render", str(moving), "--png", "x.png", cwd=tmp_path, env={"USSR_CHROMIUM": "no-such-chromium"})
    assert r.returncode == 2 and "no such executable" in r.stderr and "Traceback" not in r.stderr
    r = run_cli("render", str(moving), "--png", "x.png", "--size", "10x10", cwd=tmp_path)
    assert r.returncode == 2 and "image size" in r.stderr


def test_robot_gallery_has_a_picture_of_every_bundled_robot():
    docs = Path(__file__).resolve().parents[2] / "docs"
    text = (docs / "robots.md").read_text()
    for name in [*ussr.bundled_robots(), "millipede"]:
        assert f'src="images/robots/{name}.png"' in text, name
        with Image.open(docs / "images" / "robots" / f"{name}.png") as img:
            assert img.format == "PNG" and img.size == (480, 320)
