# SPDX-License-Identifier: MIT
"""The ``ussr view`` and ``ussr render`` subcommands."""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import zipfile
from pathlib import Path

from ..recording import Recording, load_recording


def open_source(name: str, legs=None) -> Recording:
    """A recording file, or a description (file, bundled or generated robot) recorded at its initial
    state (one frame, controllers off)."""
    # a damaged .rec is still a recording: its error must say so, not that it is not XML
    if os.path.isfile(name) and (zipfile.is_zipfile(name) or name.endswith(".rec")):
        if legs is not None:
            raise ValueError("--legs applies only to the generated robots, not to a recording")
        return load_recording(name)
    from ..robots import load
    from ..sim import Simulation

    model = load(name, legs=legs)
    with tempfile.TemporaryDirectory(prefix="ussr-view-") as tmp:
        path = Path(tmp) / "initial.rec"
        with Simulation(model, controllers=False, record=path):
            pass
        return load_recording(path)


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT in pixels, e.g. 960x640, got {text!r}") from None
    if w < 16 or h < 16 or w > 7680 or h > 4320:
        raise argparse.ArgumentTypeError(f"image size must be 16x16 to 7680x4320, got {text!r}")
    return w, h


def camera_arg(text: str) -> tuple[float, ...]:
    try:
        v = tuple(float(x) for x in text.split(","))
    except ValueError:
        v = ()
    if len(v) not in (2, 3) or (len(v) == 3 and not v[2] > 0):
        raise argparse.ArgumentTypeError(f"expected AZ,EL or AZ,EL,ZOOM (degrees, zoom > 0), got {text!r}")
    return v


def _cmd_view(args: argparse.Namespace) -> int:
    from .page import write_page

    rec = open_source(args.file, args.legs)
    out = Path(args.output or Path(args.file).with_suffix(".html").name)
    write_page(rec, out, args.start, args.end)
    frames = f"{rec.frames} frame" + ("s" if rec.frames != 1 else "")
    print(f"{out}: replay of {len(rec.modules)} modules, {frames} ({rec.duration:.2f} s); open it in a browser")
    return 0


def _cmd_render(args: argparse.Namespace) -> int:
    from .render import render_mp4, render_png

    if not args.png and not args.mp4:
        raise ValueError("say what to make: --png OUT.png and/or --mp4 OUT.mp4")
    rec = open_source(args.file, args.legs)
    w, h = args.size
    if args.png:
        render_png(rec, args.png, args.time, w, h, label=not args.no_label, view=args.view)
        t = rec.time[0] if args.time is None else args.time
        print(f"{args.png}: t = {t:.2f} s, {len(rec.modules)} modules")
    if args.mp4:
        bar = None
        if not args.no_progress and sys.stderr.isatty():

            def bar(k: int, n: int) -> None:
                sys.stderr.write(f"\rframe {k} / {n}")
                if k == n:
                    sys.stderr.write("\n")

        render_mp4(
            rec,
            args.mp4,
            args.start,
            args.end,
            args.fps,
            args.speed,
            w,
            h,
            label=not args.no_label,
            view=args.view,
            progress=bar,
        )
        print(f"{args.mp4}: {len(rec.modules)} modules")
    return 0


def add_subcommands(sub) -> None:
    """Register ``view`` and ``render`` on the ``ussr`` command's subparsers."""
    src = "a recording (ussr-run --record FILE), or a description / bundled robot (its initial state)"
    p = sub.add_parser("view", help="write a self-contained HTML replay of a recording (opens offline)")
    p.add_argument("file", help=src)
    p.add_argument("-o", "--output", default=None, help="HTML file to write (default: FILE's name with .html)")
    p.add_argument("--start", type=float, default=None, help="first simulated second to include")
    p.add_argument("--end", type=float, default=None, help="last simulated second to include")
    p.add_argument("--legs", type=int, default=None, help="legs of the generated robot 'millipede'")
    p.set_defaults(fn=_cmd_view)

    p = sub.add_parser("render", help="a PNG picture or an MP4 video of a recording (headless Chromium, ffmpeg)")
    p.add_argument("file", help=src)
    p.add_argument("--png", default=None, metavar="OUT.png", help="write a picture at --time")
    p.add_argument("--time", type=float, default=None, help="simulated time of the picture [s] (default: first frame)")
    p.add_argument("--mp4", default=None, metavar="OUT.mp4", help="write a video from --start to --end")
    p.add_argument("--start", type=float, default=None, help="video: first simulated second (default: the start)")
    p.add_argument("--end", type=float, default=None, help="video: last simulated second (default: the end)")
    p.add_argument("--fps", type=float, default=None, help="video frames per second (default: the recording's)")
    p.add_argument("--speed", type=float, default=1.0, help="video: simulated seconds per second (default 1)")
    p.add_argument("--size", type=_size, default=(960, 640), help="WIDTHxHEIGHT in pixels (default 960x640)")
    # --camera, as for ussr-run's live view (whose --view turns the view on); --view is its old name
    p.add_argument(
        "--camera",
        "--view",
        dest="view",
        type=camera_arg,
        default=None,
        metavar="AZ,EL[,ZOOM]",
        help="camera azimuth and elevation [deg] and zoom (default -120,30,1)",
    )
    p.add_argument("--no-label", action="store_true", help="no time label in the picture")
    p.add_argument("--no-progress", action="store_true", help="no progress line while making a video")
    p.add_argument("--legs", type=int, default=None, help="legs of the generated robot 'millipede'")
    p.set_defaults(fn=_cmd_render)
