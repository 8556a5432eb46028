# SPDX-License-Identifier: MIT
"""The replay page: one self-contained HTML file with three.js (Debian's libjs-three), the viewer
script and the recording's data embedded, so it opens offline in any browser."""

from __future__ import annotations

import base64
import html
import json
import os
import re
from pathlib import Path
from typing import Optional

import numpy as np

from ..learning.log import ACTION_NAMES
from ..recording import QUAT_SCALE, Recording
from ..errors import Error

HERE = Path(__file__).resolve().parent
#: Where Debian's libjs-three puts three.js (r111); USSR_THREE_DIR overrides it.
THREE_DIR = "/usr/share/javascript/three"
THREE_FILES = ("three.min.js", "examples/js/controls/OrbitControls.js")


class ViewerError(Error):
    """The page cannot be built or rendered (a missing tool, a bad option)."""


def _three_scripts() -> list[str]:
    scripts = []
    for name in THREE_FILES:
        path = Path(os.environ.get("USSR_THREE_DIR", THREE_DIR)) / name
        if not path.is_file():
            raise ViewerError(
                f"three.js not found ({path}): install it with 'apt-get install libjs-three' "
                f"(or set USSR_THREE_DIR to a directory holding {name})"
            )
        scripts.append(path.read_text(encoding="utf-8"))
    return scripts


def _b64(a: np.ndarray, dtype: str) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype=dtype).tobytes()).decode("ascii")


def _rewards(rec: Recording) -> tuple[list, Optional[str]]:
    """(time, reward) points for the chart: the supervisor's rewards, else the mean reward the learners
    logged per iteration (iteration 0 is the start, before any reward)."""
    sup = [[t, r] for t, _, r in rec.events["rewards"] if np.isfinite(r)]
    if sup:
        return sup, "supervisor"
    per_it: dict[int, list] = {}
    for t, _module, it, row, _action, r in rec.events["learning"]:
        if it > 0 and row == 0 and np.isfinite(r):
            per_it.setdefault(it, []).append((t, r))
    if not per_it:
        return [], None
    return [[min(t for t, _ in v), float(np.mean([r for _, r in v]))] for _, v in sorted(per_it.items())], "learners"


LOG_CHARS = 160  # a log line is cut to this on the page


def page_data(rec: Recording, start: Optional[float] = None, end: Optional[float] = None) -> dict:
    """The viewer's data: geometry, frames between simulated times start and end, and events."""
    t = rec.time
    first = 0 if start is None else rec.frame_at(start)
    last = rec.frames - 1 if end is None else rec.frame_at(end)
    if last < first:
        raise ViewerError(f"--end ({end:g} s) is before --start ({start:g} s)")
    sl = slice(first, last + 1)
    t0, t1 = float(t[first]), float(t[last])
    actions = sorted([e[0], e[1], e[4]] for e in rec.events["learning"] if e[3] == 0)
    table_mode = any(e[3] > 0 for e in rec.events["learning"])
    rewards, reward_source = _rewards(rec)
    h = rec.header
    desc = h.get("description", {}).get("source") or "recording"
    return {
        "title": f"{Path(desc).name}, seed {h.get('seed')}",
        "fps": rec.fps,
        "t0": t0,
        "frames": last - first + 1,
        "parts": int(rec.part_pos.shape[1]),
        "modules": [{k: m[k] for k in ("name", "kind", "type", "parts", "connectors")} for m in rec.modules],
        "shapes": h["shapes"],
        "terrain": rec.terrain,
        "time": _b64(t[sl] - t0, "<f8"),
        "pos": _b64(rec.part_pos[sl], "<f4"),
        "quat": _b64(np.rint(rec.part_quat[sl] * QUAT_SCALE), "<i2"),
        "quat_scale": QUAT_SCALE,
        # packets of all modules since the recording started, sampled every simulated second
        "message_time": _b64(rec.message_time - t0, "<f8"),
        "messages": _b64(rec.messages.sum(axis=1), "<i4"),
        "connections": {
            "initial": [list(c) for c in sorted(rec.connections_at(t0))],
            "changes": [c for c in rec.events["connections"] if t0 < c[0] <= t1],
        },
        "actions": actions,
        "action_names": None if table_mode else list(ACTION_NAMES),
        "rewards": [r for r in rewards if t0 <= r[0] <= t1],
        "reward_source": reward_source,
        "faults": sorted(f[0] for f in rec.events["faults"]),  # times of controller faults
        # the controllers' log lines in the shown stretch, at their times (module index, text)
        "logs": sorted([t - t0, int(m), str(text)[:LOG_CHARS]] for t, m, text in rec.events["logs"] if t0 <= t <= t1),
    }


# Characters that could end or comment out the data's script element (<, >, &: "</script>", "<!--"),
# or end a JavaScript line (U+2028/2029), as JSON escapes: the data parses back the same.
_SCRIPT_SAFE = {ord("<"): "\\u003c", ord(">"): "\\u003e", ord("&"): "\\u0026", 0x2028: "\\u2028", 0x2029: "\\u2029"}


def script_json(data) -> str:
    """`data` as JSON that is safe inside a <script> element, whatever strings it holds."""
    return json.dumps(data, separators=(",", ":")).translate(_SCRIPT_SAFE)


def _embed_script(code: str) -> str:
    # nothing inside may close the script element early
    return "<script>\n" + code.replace("</script", "<\\/script") + "\n</script>"


def build_page(rec: Recording, start: Optional[float] = None, end: Optional[float] = None) -> str:
    """The whole replay page as a string."""
    return page_html(page_data(rec, start, end))


def page_html(data: dict, live: bool = False) -> str:
    """The page for viewer data: a replay (page_data), or with live.js the live view (viewer/live.py)."""
    scripts = ["viewer.js", "live.js"] if live else ["viewer.js"]
    fields = {
        "TITLE": html.escape(f"ussr {'live' if live else 'replay'}: {data['title']}"),
        "DATA": script_json(data),
        "SCRIPTS": "\n".join(
            _embed_script(s) for s in (*_three_scripts(), *((HERE / n).read_text("utf-8") for n in scripts))
        ),
    }
    template = (HERE / "template.html").read_text(encoding="utf-8")
    # one pass over the template, so nothing substituted is substituted again
    return re.sub(r"\{\{(\w+)\}\}", lambda m: fields[m.group(1)], template)


def write_page(rec: Recording, out: os.PathLike, start: Optional[float] = None, end: Optional[float] = None) -> Path:
    """Write the replay page to `out` and return its path."""
    out = Path(out)
    out.write_text(build_page(rec, start, end), encoding="utf-8")
    return out
