# SPDX-License-Identifier: MIT
"""One atheris harness, run by fuzz/run.py in its own process (a crash ends the process):

    python -m fuzz.harness NAME [libFuzzer options] [CORPUS_DIR ...]

NAME is one of TARGETS. Each input goes through the public API that reads that kind of file (or,
for ``wire``, the protocol codec's decoders, which answer with a status); the only exceptions allowed
are ussr's documented error classes (ussr.errors.Error and its
subclasses, e.g. DescriptionError, RecordingError). Anything else, a crash (segfault, abort), an
input that takes longer than -timeout, or memory over -rss_limit_mb is a finding: libFuzzer stops
and writes the input as crash-*/timeout-*/oom-* into -artifact_prefix.
"""

from __future__ import annotations

import os
import re
import shutil
import struct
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


# the wire codec (cpp/controllers/protocol, bound as _core.protocol): each decoded message encoded back
P = _core.protocol
# every message's encoder and every family's block codec, from the codec's own tables: a decoded
# message's fields are its encoder's arguments
ENCODE = {e["op"]: getattr(P, "encode_" + e["name"].lower()) for e in P.OPCODES}
SENSORS = {
    f["family"]: (getattr(P, f"decode_{f['name'].lower()}_sensors"), getattr(P, f"encode_{f['name'].lower()}_sensors"))
    for f in P.FAMILIES
}  # family: (decode, encode)


def _same(a, b) -> bool:
    """Decoded fields equal, a NaN equal to a NaN (a float's NaN payload may change on its way through
    Python's double, which is why the bytes alone are not compared)."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (a != a and b != b)
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    return a == b


def _round_trip(what: str, data: bytes, fields: dict, again: bytes, decode) -> None:
    """A message that decoded encodes back to its bytes (or, with a NaN, to bytes that decode the same)."""
    if again != data and not _same(decode(again), fields):
        raise AssertionError(f"{what} {data.hex()} decodes to {fields} but encodes back to {again.hex()}")


def wire(data: bytes) -> None:
    """The wire codec's decoders: after a first byte that gives a connector count, the input is a
    stream of frames, each found with frame_peek and decoded with decode_message, as the simulator
    and the SDK read them, then once more one frame's opcode and payload (and one sensor block);
    every sensor block is decoded for each family (the same input as fuzz/wire_fuzzer.c). The only outcomes
    allowed are a status or a message that encodes back to the same bytes (one codec, both ways);
    an exception or a message that does not survive the round trip is a finding."""
    if not data:
        return
    connectors, pos = data[0] % 10, 1
    while pos < len(data):
        status, length = P.frame_peek(data[pos : pos + 65535])
        if status != P.OK:
            _feature(0xEF, status)
            break
        _frame(data[pos + 2 : pos + 2 + length], connectors)
        pos += 2 + length
    # the rest once more as one frame's opcode and payload: a mutation need not keep a length consistent
    if len(data) - 1 <= P.MAX_FRAME:
        _frame(data[1:], connectors)
    _sensors(data[1:256], connectors)


def _feature(*values: int) -> None:
    """outcome() for a few small integers, without its text rewriting (a frame stream has many)."""
    _FEATURE[zlib.crc32(bytes(v & 0xFF for v in values)) % _FEATURES]()


def _frame(body: bytes, connectors: int) -> None:
    status, op, fields = P.decode_message(body)
    _feature(op, status, len(body))  # the C decoders have no counters here: their outcomes guide
    if status != P.OK:
        return
    frame = struct.pack("<H", len(body)) + body
    _round_trip(f"frame {op:#x}", frame, fields, ENCODE[op](**fields), lambda b: P.decode_message(b[2:])[2])
    if op == P.OP_TICK:
        _sensors(fields["sensors"], connectors)


def _sensors(block: bytes, connectors: int) -> None:
    for family, (decode, encode) in SENSORS.items():
        status, s = decode(block, connectors)
        _feature(0xEE, family, connectors, status)
        if status == P.OK:
            _round_trip(
                f"sensor block of family {family}", block, s, encode(**s), lambda b, d=decode: d(b, connectors)[1]
            )


TARGETS = {
    "description": description,
    "legacy": description,
    "parameters": parameters,
    "recording": recording,
    "wire": wire,
}


def main() -> None:
    name = sys.argv[1]
    target = TARGETS[name]
    atheris.Setup([sys.argv[0], *sys.argv[2:]], target)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
