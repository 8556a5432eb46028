# SPDX-License-Identifier: MIT
"""One atheris harness, run by fuzz/run.py in its own process (a crash ends the process):

    python -m fuzz.harness NAME [libFuzzer options] [CORPUS_DIR ...]

NAME is one of TARGETS. Each input goes through the public API that reads that kind of file; the
only exceptions allowed are ussr's documented error classes (ussr.errors.Error and its
subclasses, e.g. DescriptionError, RecordingError). Anything else, a crash (segfault, abort), an
input that takes longer than -timeout, or memory over -rss_limit_mb is a finding: libFuzzer stops
and writes the input as crash-*/timeout-*/oom-* into -artifact_prefix.
"""

from __future__ import annotations

import os
import re
import shutil
import sys
import tempfile
import zlib
from pathlib import Path

import atheris

from fuzz.members import members_archive

with atheris.instrument_imports(include=["ussr"]):  # Python coverage of ussr's own readers
    import ussr  # noqa: F401  (loads the core; its C++ has no coverage counters: built by gcc)
    from ussr import _core
    from ussr.errors import Error
    from ussr.recording import load_recording
    from ussr.viewer.page import page_data, script_json

# inputs are written here (fuzz/run.py makes it on tmpfs and removes it: libFuzzer ends the process
# with exit(), past Python's atexit)
WORK = os.environ.get("USSR_FUZZ_WORK") or tempfile.mkdtemp(prefix="ussr-fuzz-")
ROOT = Path(__file__).resolve().parents[1]
# files an input may refer to by name (a legacy SIMULATION's morphology, <parameters file=...>)
shutil.copy(ROOT / "tests" / "data" / "legacy_snake.xml", WORK)
shutil.copy(ROOT / "calibration" / "parameters" / "world.toml", os.path.join(WORK, "p.toml"))


# libFuzzer sees the coverage of instrumented Python only; the core's C++ parsers are built by gcc,
# without libFuzzer's counters. So each distinct outcome of a call (an error message with its
# numbers and quoted names taken out, or the shape of what loaded) counts as coverage too: it runs
# one of these small instrumented functions, picked by the outcome's hash.
_FEATURES = 4096
_ns: dict = {}
exec("\n".join(f"def f{i}(): return {i}" for i in range(_FEATURES)), _ns)
_FEATURE = [atheris.instrument_func(_ns[f"f{i}"]) for i in range(_FEATURES)]


def outcome(text: str) -> None:
    text = re.sub(r"'[^']*'|\"[^\"]*\"", "'S'", text.replace(WORK, ""))
    _FEATURE[zlib.crc32(re.sub(r"\d+(\.\d*)?(e[-+]?\d+)?", "N", text).encode()) % _FEATURES]()


def _write(data: bytes, name: str) -> str:
    path = os.path.join(WORK, name)
    with open(path, "wb") as f:
        f.write(data)
    return path


def description(data: bytes) -> None:
    """Our XML format and the legacy USSR formats (MODULES, SIMULATION): the core's loader picks by
    the root element. The work folder holds a legacy morphology and a parameter file that inputs
    may refer to, and the input itself (a file referring to itself must be an error, not a loop)."""
    path = _write(data, "input.xml")
    try:
        model = _core.load_description(path)
        outcome("loaded " + " ".join(sorted({m.type for m in model.modules})) + f" {min(len(model.modules), 20)}")
        _core.validate(model)
    except Error as e:
        outcome(f"{type(e).__name__} {e}")


def parameters(data: bytes) -> None:
    """Parameter files (TOML), from a file and from a string."""
    path = _write(data, "input.toml")
    try:
        outcome(f"loaded {len(_core.load_parameters(path).keys())}")
    except Error as e:
        outcome(f"{type(e).__name__} {e}")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return
    try:
        _core.parse_parameters(text, "input.toml")
    except Error:
        pass


def recording(data: bytes) -> None:
    """Recording files: as they are (odd first byte), or as members packed into a valid archive
    (even); a recording that loads is also turned into the replay page's data."""
    if not data:
        return
    body = data[1:] if data[0] & 1 else members_archive(data[1:])
    path = _write(body, "input.rec")
    try:
        rec = load_recording(path)
    except Error as e:
        return outcome(f"{type(e).__name__} {e}")
    outcome(f"loaded {min(rec.frames, 50)} {len(rec.modules)}")
    try:
        script_json(page_data(rec))  # the viewer relies on the fields the reader checked
    except Error:
        pass


TARGETS = {"description": description, "legacy": description, "parameters": parameters, "recording": recording}


def main() -> None:
    name = sys.argv[1]
    target = TARGETS[name]
    atheris.Setup([sys.argv[0], *sys.argv[2:]], target)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
