# SPDX-License-Identifier: MIT
"""Pictures and videos of a recording: the replay page in headless Chromium, one screenshot per frame,
joined into an MP4 by ffmpeg."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Callable, Optional

from ..recording import Recording
from .browser import Browser
from .page import ViewerError, write_page


class Renderer:
    """The recording's page open in headless Chromium in render mode (the scene only); frame(t) is a
    PNG of simulated time t. A context manager; one browser serves any number of frames."""

    def __init__(self, rec: Recording, width: int, height: int, label: bool, view=None, start=None, end=None):
        self._dir = tempfile.mkdtemp(prefix="ussr-render-")
        self.browser: Optional[Browser] = None
        fragment = "ui=0" + ("" if label else "&label=0")
        if view is not None:
            fragment += "".join(f"&{k}={v:g}" for k, v in zip(("az", "el", "zoom"), view))
        try:
            page = write_page(rec, Path(self._dir) / "replay.html", start, end)
            self.browser = Browser(width, height)
            self.browser.open_viewer(page, fragment=fragment)
        except BaseException:
            self.close()
            raise

    def frame(self, t: float) -> bytes:
        stats = self.browser.evaluate(f"ussrViewer.seek({float(t)!r})")
        if self.browser.errors:
            raise ViewerError("the replay page reported errors: " + "; ".join(self.browser.errors[:3]))
        if not stats or stats.get("triangles", 0) == 0:
            raise ViewerError(f"the replay page drew nothing at t = {t:g} s")
        return self.browser.screenshot()

    def close(self) -> None:
        if self.browser is not None:
            self.browser.close()
        shutil.rmtree(self._dir, ignore_errors=True)

    def __enter__(self) -> "Renderer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _check_time(rec: Recording, t: float, what: str) -> float:
    t0, t1 = float(rec.time[0]), float(rec.time[-1])
    if not t0 - 1e-9 <= t <= t1 + 1e-9:
        raise ViewerError(f"{what} {t:g} s is outside the recording ({t0:g} to {t1:g} s)")
    return t


def render_png(
    rec: Recording,
    out: os.PathLike,
    t: Optional[float] = None,
    width: int = 960,
    height: int = 640,
    label: bool = True,
    view: Optional[tuple] = None,
) -> Path:
    """Write a PNG picture of the recording at simulated time t (default: the first frame); `view` is the
    camera's (azimuth, elevation[, zoom]) in degrees."""
    t = float(rec.time[0]) if t is None else _check_time(rec, float(t), "--time")
    with Renderer(rec, width, height, label, view) as r:
        png = r.frame(t)
    out = Path(out)
    out.write_bytes(png)
    return out


def render_mp4(
    rec: Recording,
    out: os.PathLike,
    start: Optional[float] = None,
    end: Optional[float] = None,
    fps: Optional[float] = None,
    speed: float = 1.0,
    width: int = 960,
    height: int = 640,
    label: bool = True,
    view: Optional[tuple] = None,
    progress: Optional[Callable[[int, int], None]] = None,
) -> Path:
    """Write an H.264 MP4 of the recording from start to end (simulated seconds; default: all of it),
    `fps` video frames per second (default: the recording's) at `speed` simulated seconds per second."""
    ffmpeg = shutil.which(os.environ.get("USSR_FFMPEG", "ffmpeg"))
    if ffmpeg is None:
        raise ViewerError("ffmpeg not found: install it with 'apt-get install ffmpeg' (or set USSR_FFMPEG)")
    start = float(rec.time[0]) if start is None else _check_time(rec, float(start), "--start")
    end = float(rec.time[-1]) if end is None else _check_time(rec, float(end), "--end")
    fps = rec.fps if fps is None else float(fps)
    if not fps > 0 or not speed > 0:
        raise ViewerError(f"--fps and --speed must be positive, got {fps:g} and {speed:g}")
    if end <= start:
        raise ViewerError(f"--end ({end:g} s) must be after --start ({start:g} s)")
    n = int((end - start) / speed * fps + 1e-9) + 1
    out = Path(out)
    cmd = [
        ffmpeg,
        "-hide_banner",
        "-loglevel",
        "error",
        "-y",
        "-f",
        "image2pipe",
        "-c:v",
        "png",
        "-framerate",
        f"{fps:g}",
        "-i",
        "-",
        "-vf",
        "pad=ceil(iw/2)*2:ceil(ih/2)*2",
        "-c:v",
        "libx264",
        "-pix_fmt",
        "yuv420p",
        "-movflags",
        "+faststart",
        str(out),
    ]
    with Renderer(rec, width, height, label, view, start, end) as r:
        enc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        try:
            for k in range(n):
                enc.stdin.write(r.frame(min(end, start + k * speed / fps)))
                if progress is not None:
                    progress(k + 1, n)
            enc.stdin.close()
            err = enc.stderr.read().decode(errors="replace")
            if enc.wait(timeout=120) != 0:
                raise ViewerError(f"ffmpeg failed (status {enc.returncode}): {err.strip()[-500:]}")
        except BrokenPipeError:
            enc.wait(timeout=30)
            raise ViewerError(f"ffmpeg failed: {enc.stderr.read().decode(errors='replace').strip()[-500:]}") from None
        finally:
            if enc.poll() is None:
                enc.kill()
                enc.wait()
    return out
