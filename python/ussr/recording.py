# SPDX-License-Identifier: MIT
"""Recording runs: part poses, joint angles, connections, packet counts and learning events at a fixed
rate of simulated time, in one compact file that ``ussr view`` and ``ussr render`` replay.

The file (format ``ussr-recording`` version 1, docs/recording.md) is a ZIP archive that
``numpy.load`` opens as it is:

=================  =============  ===========================================================
``header.json``    JSON           format, version, fps, dt, seed, the description (source and
                                  text), every module (name, type, kind, labels, controller,
                                  parts with their shapes, connectors), the shapes, the terrain
``time.npy``       float64 [F]    simulated time of each frame [s]
``part_pos.npy``   float32 [F,P,3]  part frame positions [m], parts in module order
``part_quat.npy``  int16 [F,P,4]  part orientations (w, x, y, z) times 32767
``joint_angle.npy`` float32 [F,J]  joint angles [rad], joints in module order
``message_time.npy`` float64 [K]  times the packet counters were read: the start, then every
                                  simulated second, and the end [s]
``messages.npy``   int32 [K,M,3]  packets sent, received, dropped by each module since the
                                  recording started, at those times
``events.json``    JSON           connections at the start and their changes, controller log
                                  lines, faults, learner iterations, supervisor rewards, steering
                                  actions (docs/viewing.md)
=================  =============  ===========================================================

The world copies the state into memory inside its step loop (``World.keep_frames``); every 5
simulated seconds the recorder appends the copies to temporary files next to the output, so memory
stays flat however long the run. The archive is assembled when the recorder closes (also when the
run ends with an exception or Ctrl-C inside ``with Simulation(...)``).
"""

from __future__ import annotations

import io
import json
import math
import os
import shutil
import struct
import tempfile
import tokenize
import zipfile
import zlib
from array import array
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional, Sequence, Union

import numpy as np

from . import _core
from .errors import Error
from .learning import log as learner_log

FORMAT, VERSION = "ussr-recording", 1
DEFAULT_FPS = 25.0  # USSR renders 25 frames per simulated second
QUAT_SCALE = 32767.0


# frame arrays: name -> dtype; shapes are [frames] + per-frame shape
_ARRAYS = {"part_pos": "<f4", "part_quat": "<i2", "joint_angle": "<f4", "messages": "<i4"}

PathLike = Union[str, "os.PathLike[str]"]

#: A scheduler of simulated time: ``every(period, fn)`` calls ``fn()`` every `period` simulated seconds
#: from now on, between physics steps, and returns a function that stops the calls. What the recorder
#: needs of whatever runs the world (``Simulation.record`` adapts ``Simulation.every`` to it).
Every = Callable[[float, Callable[[], None]], Callable[[], None]]


class RecordingError(Error):
    """A recording file that cannot be read, or a recorder that cannot be started."""


def _module_table(world: _core.World) -> tuple[list[dict], list[dict]]:
    """Per-module header entries and the distinct part shapes they refer to."""
    shapes: list[dict] = []
    index: dict[tuple, int] = {}
    modules = []
    part = joint = 0
    for m, d in enumerate(world.model.modules):
        parts = []
        for p in range(world.num_parts(m)):
            s = world.part_shape(m, p)
            points = np.round(np.asarray(s.points), 7).ravel().tolist()
            key = (tuple(points), tuple(map(tuple, s.faces)))
            if key not in index:
                index[key] = len(shapes)
                shapes.append({"points": points, "faces": [list(f) for f in s.faces]})
            parts.append({"name": s.name, "shape": index[key]})
        connectors = []
        for c in range(world.num_connectors(m)):
            g = world.connector_geometry(m, c)
            connectors.append(
                {
                    "part": g.part,
                    "pos": [round(float(v), 7) for v in g.pos],
                    "normal": [round(float(v), 7) for v in g.normal],
                    "male": bool(g.male),
                }
            )
        modules.append(
            {
                "name": d.name,
                "type": d.type,
                "kind": world.module_kind(m).name,
                "labels": list(d.labels),
                "controller": d.controller,
                "controller_args": d.controller_args,
                "first_part": part,
                "parts": parts,
                "first_joint": joint,
                "joints": world.num_joints(m),
                "connectors": connectors,
            }
        )
        part += len(parts)
        joint += world.num_joints(m)
    return modules, shapes


def terrain_table(model: _core.Model) -> list[dict]:
    """The model's terrain pieces for a header or a page (docs/recording.md): shape, pose, size,
    material, and a height field's samples."""
    out = []
    for t in model.terrain:
        d = {
            "shape": t.shape.name,
            "element": t.element,
            "name": t.name,
            "pos": [round(float(v), 7) for v in t.pose.pos],
            "rot": [round(float(v), 7) for v in t.pose.rot],
            "size": [round(float(v), 7) for v in t.size],
            "material": t.material.name,
            "friction": float(t.material.friction),
        }
        if t.shape == _core.TerrainShape.heightfield:
            d.update(rows=t.rows, cols=t.cols, heights=np.round(np.asarray(t.heights), 7).tolist())
        out.append(d)
    return out


def _description(model: _core.Model) -> dict:
    """Where the model came from and, if that is a readable file, its text."""
    text = None
    try:
        if model.source and os.path.isfile(model.source):
            text = Path(model.source).read_text(encoding="utf-8", errors="replace")
    except OSError:
        pass
    return {"source": model.source, "text": text}


class Recorder:
    """Records a world from now on at `fps` frames per simulated second into `path`.

    Made by ``Simulation(..., record=path)`` or ``sim.record(path)`` from what it records and no more:
    the world (and the model it was built from, ``world.model``), the controller host for the packet
    counters (None: no controllers), `every`, a scheduler of the simulated time the world runs in, and
    the lists the runner appends controller events and steering actions to (read when the file is
    written). The world itself copies the state every 1/fps of simulated time, rounded to whole
    physics steps (4 at 25 fps and dt = 10 ms), inside its step loop; every FLUSH_PERIOD of simulated
    time the recorder moves the copies to disk and samples the packet counters. Call ``reward()`` to
    store a supervisor's reward; ``close()`` (done by ``Simulation.close``) writes the file. Recording
    never changes the run.
    """

    # simulated seconds between moves to disk and packet-counter samples: a move costs 0.1-0.4 ms,
    # about 1% of 5 s of the cheapest robot's physics (the two-wheeler: 1000 steps of 10-50 us)
    FLUSH_PERIOD = 5.0
    # simulated seconds between packet-counter samples: one call per module with a controller, so a
    # replay's counters move every second instead of every flush
    COUNTER_PERIOD = 1.0

    def __init__(
        self,
        world: _core.World,
        host: Optional[_core.ControllerHost],
        every: Every,
        path: PathLike,
        fps: float = DEFAULT_FPS,
        *,
        events: Sequence[_core.HostEvent] = (),
        steering: Sequence[dict] = (),
    ):
        fps, dt, model = float(fps), world.dt, world.model
        if not (fps > 0 and fps * dt <= 1.0 + 1e-9):
            raise ValueError(
                f"record fps must be in (0, {1.0 / dt:g}] (one frame per physics step at most), got {fps:g}"
            )
        self.path = Path(path)
        if self.path.is_dir():
            raise RecordingError(f"{self.path}: is a directory, not a recording file name")
        parent = self.path.parent
        if not parent.is_dir():
            raise RecordingError(f"{self.path}: directory {parent} does not exist")
        interval = max(1, round(1.0 / (fps * dt)))
        self.fps = 1.0 / (interval * dt)
        self._world, self._host, self._host_events, self._steering = world, host, events, steering
        self._start = world.time
        modules, shapes = _module_table(world)
        self._header = {
            "format": FORMAT,
            "version": VERSION,
            "fps": self.fps,
            "dt": dt,
            "seed": world.seed,
            "start_time": self._start,
            "ussr_version": _core.__version__,
            "description": _description(model),
            "world": {"gravity": model.world.gravity, "ground": model.world.ground.name},
            "modules": modules,
            "shapes": shapes,
            "terrain": terrain_table(model),
        }
        n = world.num_modules()
        self._controlled = [m for m in range(n) if host is not None and host.has_controller(m)]
        self._counts0 = self._counts()
        self._tmp = tempfile.mkdtemp(prefix=f".{self.path.name}.", dir=parent)
        self._files = {k: open(os.path.join(self._tmp, k), "wb") for k in _ARRAYS}
        self._times = array("d")
        self._message_times = array("d")
        self._events: dict[str, list] = {
            "initial_connections": sorted(
                [c.module_a, c.connector_a, c.module_b, c.connector_b] for c in world.connections()
            ),
            "connections": [],
            "rewards": [],
        }
        self._closed = False
        self._sample_messages()
        world.keep_frames(interval)  # the first frame is taken now
        cancels = [every(self.FLUSH_PERIOD, self._flush)]
        if self._controlled:
            cancels.append(every(self.COUNTER_PERIOD, self._sample_messages))
        self._cancel = lambda: [c() for c in cancels]

    @property
    def frames(self) -> int:
        """Frames moved to disk so far."""
        return len(self._times)

    @property
    def closed(self) -> bool:
        return self._closed

    def _counts(self) -> np.ndarray:
        c = np.zeros((self._world.num_modules(), 3), np.int32)
        for m in self._controlled:
            k = self._host.counters(m)
            c[m] = (k.sent, k.received, k.dropped)
        return c

    def _sample_messages(self) -> None:
        if self._message_times and self._message_times[-1] == self._world.time:
            return  # nothing can have been sent since
        self._message_times.append(self._world.time)
        self._files["messages"].write((self._counts() - self._counts0).tobytes())

    def _flush(self) -> None:
        """Move the frames the world kept to disk, and sample the packet counters."""
        f = self._world.take_frames()
        self._times.extend(f["time"])
        self._files["part_pos"].write(f["part_pos"].tobytes())
        self._files["part_quat"].write(np.rint(f["part_quat"] * QUAT_SCALE).astype(np.int16).tobytes())
        self._files["joint_angle"].write(f["joint_angle"].tobytes())
        for t, connected, *k in f["connection_changes"]:
            self._events["connections"].append([t, "connect" if connected else "disconnect", *k])
        self._sample_messages()

    def reward(self, value: float, iteration: Optional[int] = None, time: Optional[float] = None) -> None:
        """Store a reward given at `time` (default: now), e.g. by an experiment's supervisor."""
        t = self._world.time if time is None else float(time)
        self._events["rewards"].append([t, None if iteration is None else int(iteration), float(value)])

    def _controller_events(self) -> dict[str, list]:
        logs, faults, learning = [], [], []
        for e in self._host_events:
            if e.time < self._start - 1e-9:
                continue
            if e.kind == _core.HostEventKind.log:
                logs.append([e.time, e.module, e.text])
                line = learner_log.parse(e.text)
                if line:
                    learning.append([e.time, e.module, line.iteration, line.row, line.action, line.reward])
            elif e.fault or e.kind == _core.HostEventKind.refused:
                faults.append([e.time, e.module, e.kind.name, e.text])
        return {"logs": logs, "faults": faults, "learning": learning}

    def close(self) -> Path:
        """Stop recording and write the file (idempotent); returns its path."""
        if self._closed:
            return self.path
        self._closed = True
        self._cancel()
        try:
            self._world.keep_frames(0)
            self._flush()
            for fh in self._files.values():
                fh.close()
            w = self._world
            frames, samples = len(self._times), len(self._message_times)
            shapes = {
                "part_pos": (frames, w.num_parts_total(), 3),
                "part_quat": (frames, w.num_parts_total(), 4),
                "joint_angle": (frames, w.num_joints_total()),
                "messages": (samples, w.num_modules(), 3),
            }
            partial = self.path.with_name(self.path.name + ".partial")
            with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED, compresslevel=6) as z:
                z.writestr("header.json", json.dumps({**self._header, "frames": frames}))
                _write_npy(z, "time", np.frombuffer(self._times, np.float64))
                _write_npy(z, "message_time", np.frombuffer(self._message_times, np.float64))
                for name, dtype in _ARRAYS.items():
                    _write_npy_file(z, name, os.path.join(self._tmp, name), dtype, shapes[name])
                steering = [e for e in self._steering if e["time"] >= self._start - 1e-9]  # docs/viewing.md
                z.writestr(
                    "events.json", json.dumps({**self._events, **self._controller_events(), "steering": steering})
                )
            os.replace(partial, self.path)
        finally:
            shutil.rmtree(self._tmp, ignore_errors=True)
        return self.path


def _write_npy(z: zipfile.ZipFile, name: str, a: np.ndarray) -> None:
    buf = io.BytesIO()
    np.save(buf, a)
    z.writestr(name + ".npy", buf.getvalue())


def _write_npy_file(z: zipfile.ZipFile, name: str, raw: str, dtype: str, shape: tuple) -> None:
    """Stream a raw little-endian file into the archive as a .npy array of this shape."""
    expected = int(np.prod(shape)) * np.dtype(dtype).itemsize
    if os.path.getsize(raw) != expected:
        raise RecordingError(f"{raw}: {os.path.getsize(raw)} bytes recorded, expected {expected}")
    with z.open(name + ".npy", "w", force_zip64=True) as out, open(raw, "rb") as src:
        np.lib.format.write_array_header_1_0(out, {"descr": dtype, "fortran_order": False, "shape": shape})
        shutil.copyfileobj(src, out, 1 << 20)


# ---- reading ------------------------------------------------------------------------------------


@dataclass
class Recording:
    """A recording loaded into memory (see the module docstring for the fields' meaning)."""

    path: Path
    header: dict
    time: np.ndarray  # [F] s
    part_pos: np.ndarray  # [F, P, 3] m (float32)
    part_quat: np.ndarray  # [F, P, 4] unit quaternions (w, x, y, z) (float32)
    joint_angle: np.ndarray  # [F, J] rad
    message_time: np.ndarray  # [K] s
    messages: np.ndarray  # [K, M, 3] packets sent, received, dropped since the recording started
    events: dict

    @property
    def fps(self) -> float:
        return float(self.header["fps"])

    @property
    def modules(self) -> list[dict]:
        return self.header["modules"]

    @property
    def frames(self) -> int:
        return len(self.time)

    @property
    def terrain(self) -> list[dict]:
        """The terrain pieces (none in a recording made before terrain existed)."""
        return self.header.get("terrain", [])

    @property
    def duration(self) -> float:
        """Simulated time from the first frame to the last [s]."""
        return float(self.time[-1] - self.time[0])

    def frame_at(self, t: float) -> int:
        """Index of the last frame at or before simulated time t (clamped to the recording)."""
        i = int(np.searchsorted(self.time, t + 1e-9, side="right")) - 1
        return min(max(i, 0), self.frames - 1)

    def module_positions(self, frame: int) -> np.ndarray:
        """[M x 3] position of each module's part 0 at a frame [m]."""
        first = [m["first_part"] for m in self.modules]
        return self.part_pos[frame, first].astype(np.float64)

    def connections_at(self, t: float) -> set[tuple[int, int, int, int]]:
        """Latched connections (module a, connector a, module b, connector b) at simulated time t."""
        now = {tuple(c) for c in self.events["initial_connections"]}
        for tc, kind, *k in self.events["connections"]:
            if tc > t + 1e-9:
                break
            (now.add if kind == "connect" else now.discard)(tuple(k))
        return now


# Low-level failures of a damaged or forged archive, turned into a RecordingError naming the member.
# (zipfile: BadZipFile for CRC and structure, NotImplementedError for an unknown compression method,
# RuntimeError for an encrypted member; zlib.error for damaged deflate data; struct.error for a
# truncated record.)
_ZIP_ERRORS = (
    zipfile.BadZipFile,
    zipfile.LargeZipFile,
    zlib.error,
    struct.error,
    OSError,
    EOFError,
    ValueError,
    NotImplementedError,
    RuntimeError,
    OverflowError,
)
# The most bytes a deflated member can expand to per compressed byte is about 1032 (deflate's own
# limit); a member claiming more is forged, and is refused before its bytes are read.
_MAX_RATIO = 1100
# dtype of each array member (the frame arrays and the two time arrays)
_DTYPES = {"time": "<f8", "message_time": "<f8", **_ARRAYS}


def load_recording(path: PathLike) -> Recording:
    """Read a recording file; raises RecordingError saying what is wrong with it and where (the
    member, and within it the field, array or byte offset). Memory stays within what the members'
    checked sizes allow: a header claiming more frames than the file holds is refused first."""
    path = Path(path)
    if not path.is_file():
        raise RecordingError(f"{path}: no such recording file")
    try:
        z = zipfile.ZipFile(path)
    except _ZIP_ERRORS as e:
        raise RecordingError(f"{path}: not a ussr recording (not a ZIP archive: {e})") from None
    with z:
        infos = _members(path, z)
        header = _json(path, z, infos["header.json"])
        _check_header(path, header)
        events = _json(path, z, infos["events.json"])
        _check_events(path, events, len(header["modules"]))
        frames = header["frames"]
        parts = sum(len(m["parts"]) for m in header["modules"])
        joints = sum(m["joints"] for m in header["modules"])
        want = {
            "time": (frames,),
            "message_time": (None,),
            "part_pos": (frames, parts, 3),
            "part_quat": (frames, parts, 4),
            "joint_angle": (frames, joints),
        }
        arrays = {k: _npy(path, z, infos[k + ".npy"], _DTYPES[k], shape) for k, shape in want.items()}
        samples = len(arrays["message_time"])
        arrays["messages"] = _npy(
            path, z, infos["messages.npy"], _DTYPES["messages"], (samples, len(header["modules"]), 3)
        )
    for name in ("time", "message_time"):
        a = arrays[name]
        if not np.all(np.isfinite(a)) or not np.all(np.diff(a) > 0):
            raise RecordingError(f"{path}: {name}.npy: times are not finite and increasing")
    quat = arrays["part_quat"].astype(np.float32) / np.float32(QUAT_SCALE)
    return Recording(
        path,
        header,
        arrays["time"],
        arrays["part_pos"],
        quat,
        arrays["joint_angle"],
        arrays["message_time"],
        arrays["messages"],
        events,
    )


def _members(path: Path, z: zipfile.ZipFile) -> dict[str, zipfile.ZipInfo]:
    """The archive's members by name, each present once, none claiming an impossible size."""
    infos: dict[str, zipfile.ZipInfo] = {}
    for i in z.infolist():
        if i.filename in infos:
            raise RecordingError(f"{path}: {i.filename}: in the archive twice")
        infos[i.filename] = i
        if i.file_size > _MAX_RATIO * i.compress_size + 4096:
            raise RecordingError(
                f"{path}: {i.filename}: claims {i.file_size} bytes from {i.compress_size} "
                f"compressed ones, more than deflate can make (a damaged or forged archive)"
            )
    for need in ("header.json", "events.json", *(k + ".npy" for k in _DTYPES)):
        if need not in infos:
            raise RecordingError(f"{path}: not a ussr recording (no {need} in the archive)")
    return infos


def _json(path: Path, z: zipfile.ZipFile, info: zipfile.ZipInfo) -> dict:
    name = info.filename
    try:
        raw = z.read(info)
    except _ZIP_ERRORS as e:
        raise RecordingError(f"{path}: {name}: damaged in the archive ({e})") from None
    try:
        value = json.loads(raw.decode("utf-8"))
    except (ValueError, UnicodeDecodeError) as e:  # the message has the line, column and offset
        raise RecordingError(f"{path}: {name}: not valid JSON ({e})") from None
    except RecursionError:  # json's parser stops at Python's recursion limit, raising this
        raise RecordingError(f"{path}: {name}: nested too deeply to be a recording's JSON") from None
    if not isinstance(value, dict):
        raise RecordingError(f"{path}: {name}: expected a JSON object")
    return value


def _npy(path: Path, z: zipfile.ZipFile, info: zipfile.ZipInfo, dtype: str, shape: tuple) -> np.ndarray:
    """One .npy member of this dtype and shape (None: any length there), its size checked against
    the member's before any array is allocated."""
    name = info.filename
    fmt = np.lib.format
    try:
        with z.open(info) as f:
            try:
                version = fmt.read_magic(f)
                if version == (1, 0):
                    got, fortran, dt = fmt.read_array_header_1_0(f)
                elif version == (2, 0):
                    got, fortran, dt = fmt.read_array_header_2_0(f)
                else:
                    raise ValueError(f"npy format version {version} (this ussr reads 1.0 and 2.0)")
            # (numpy parses the header with ast and, for old headers, tokenize)
            except (ValueError, TypeError, SyntaxError, RecursionError, MemoryError, tokenize.TokenError) as e:
                raise RecordingError(f"{path}: {name}: not a .npy array header ({e})") from None
            if dt != np.dtype(dtype) or fortran:
                raise RecordingError(
                    f"{path}: {name}: dtype {dt}{' (Fortran order)' if fortran else ''}, expected {np.dtype(dtype)}"
                )
            if len(got) != len(shape) or any(g < 0 or (w is not None and g != w) for g, w in zip(got, shape)):
                want = tuple("any" if w is None else w for w in shape)
                raise RecordingError(f"{path}: {name}: shape {got}, expected {want} from header.json")
            start = f.tell()
            nbytes = math.prod(got) * dt.itemsize  # Python ints: no overflow
            if start + nbytes != info.file_size:
                raise RecordingError(
                    f"{path}: {name}: {info.file_size - start} bytes of data after the "
                    f"header at offset {start}, shape {got} needs {nbytes}"
                )
            buf = bytearray(nbytes)
            if f.readinto(buf) != nbytes:
                raise RecordingError(f"{path}: {name}: the data ends early")
    except _ZIP_ERRORS as e:
        raise RecordingError(f"{path}: {name}: damaged in the archive ({e})") from None
    return np.frombuffer(buf, dt).reshape(got)


# ---- the header's and events' fields, checked before anything relies on them --------------------


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_time(v) -> bool:
    return _is_num(v) and math.isfinite(v)


def _fail(path: Path, where: str, what: str):
    raise RecordingError(f"{path}: {where}: {what}")


def _check_header(path: Path, h: dict) -> None:
    """Every header field the readers (this module, the viewer) use has the type and range they need."""
    w = "header.json"
    if h.get("format") != FORMAT:
        _fail(path, w, f"format is {h.get('format')!r}, not {FORMAT!r}")
    if h.get("version") != VERSION or not _is_int(h.get("version")):
        _fail(path, w, f"version {h.get('version')!r} is not supported (this ussr reads version {VERSION})")
    for key in ("fps", "dt"):
        if not (_is_time(h.get(key)) and h[key] > 0):
            _fail(path, w, f"'{key}' must be a positive number, got {h.get(key)!r}")
    if not (_is_int(h.get("frames")) and h["frames"] >= 1):
        _fail(path, w, f"'frames' must be an integer >= 1, got {h.get('frames')!r}")
    d = h.get("description", {})
    if not isinstance(d, dict) or not isinstance(d.get("source", ""), (str, type(None))):
        _fail(path, w, "'description' must be an object whose 'source' is a string")
    shapes, modules = h.get("shapes"), h.get("modules")
    if not isinstance(shapes, list):
        _fail(path, w, "missing list 'shapes'")
    for i, s in enumerate(shapes):
        pts = s.get("points") if isinstance(s, dict) else None
        faces = s.get("faces") if isinstance(s, dict) else None
        if not (isinstance(pts, list) and len(pts) % 3 == 0 and all(_is_time(v) for v in pts)):
            _fail(path, f"{w}: shapes[{i}]", "'points' must be a list of x, y, z numbers")
        n = len(pts) // 3
        if not (
            isinstance(faces, list)
            and all(isinstance(f, list) and all(_is_int(k) and 0 <= k < n for k in f) for f in faces)
        ):
            _fail(path, f"{w}: shapes[{i}]", f"'faces' must be lists of indices of its {n} points")
    _check_terrain(path, h.get("terrain", []))
    if not isinstance(modules, list):
        _fail(path, w, "missing list 'modules'")
    part = joint = 0
    for i, m in enumerate(modules):
        where = f"{w}: modules[{i}]"
        if not isinstance(m, dict):
            _fail(path, where, "not an object")
        for key in ("name", "type", "kind"):
            if not isinstance(m.get(key), str):
                _fail(path, where, f"'{key}' must be a string, got {m.get(key)!r}")
        parts, conns = m.get("parts"), m.get("connectors")
        if not isinstance(parts, list) or not isinstance(conns, list):
            _fail(path, where, "'parts' and 'connectors' must be lists")
        for j, p in enumerate(parts):
            if not (
                isinstance(p, dict)
                and isinstance(p.get("name"), str)
                and _is_int(p.get("shape"))
                and 0 <= p["shape"] < len(shapes)
            ):
                _fail(path, f"{where}.parts[{j}]", f"needs a 'name' and a 'shape' index of the {len(shapes)} shapes")
        for j, c in enumerate(conns):
            if not (
                isinstance(c, dict)
                and _is_int(c.get("part"))
                and 0 <= c["part"] < len(parts)
                and isinstance(c.get("male"), bool)
                and all(
                    isinstance(c.get(k), list) and len(c[k]) == 3 and all(_is_time(v) for v in c[k])
                    for k in ("pos", "normal")
                )
            ):
                _fail(
                    path,
                    f"{where}.connectors[{j}]",
                    "needs 'part' (an index of its parts), 'pos', 'normal' (3 numbers each) and 'male' (true or false)",
                )
        if m.get("first_part") != part or m.get("first_joint") != joint:
            _fail(
                path,
                where,
                f"'first_part' and 'first_joint' must be {part} and {joint} (the modules before it), "
                f"got {m.get('first_part')!r} and {m.get('first_joint')!r}",
            )
        if not (_is_int(m.get("joints")) and m["joints"] >= 0):
            _fail(path, where, f"'joints' must be an integer >= 0, got {m.get('joints')!r}")
        part, joint = part + len(parts), joint + m["joints"]


def _check_terrain(path: Path, terrain) -> None:
    """The terrain pieces the replay page draws: known shapes, finite poses, positive sizes, and a
    height field's samples within the core's bounds."""
    w = "header.json"
    if not isinstance(terrain, list) or len(terrain) > _core.MAX_TERRAIN_PIECES:
        _fail(path, w, f"'terrain' must be a list of at most {_core.MAX_TERRAIN_PIECES} pieces")
    shapes = {s.name for s in _core.TerrainShape.__members__.values()}
    samples = 0
    for i, t in enumerate(terrain):
        where = f"{w}: terrain[{i}]"
        if not (isinstance(t, dict) and t.get("shape") in shapes):
            _fail(path, where, f"needs a 'shape' of {', '.join(sorted(shapes))}")
        for key, n in (("pos", 3), ("rot", 4), ("size", 3)):
            v = t.get(key)
            if not (isinstance(v, list) and len(v) == n and all(_is_time(x) for x in v)):
                _fail(path, where, f"'{key}' must be {n} finite numbers")
        if not all(x > 0 for x in t["size"]):
            _fail(path, where, "'size' must be positive")
        if not isinstance(t.get("material", ""), str):
            _fail(path, where, "'material' must be a string")
        if t["shape"] != "heightfield":
            continue
        rows, cols, heights = t.get("rows"), t.get("cols"), t.get("heights")
        if not (
            _is_int(rows)
            and _is_int(cols)
            and 2 <= rows <= _core.MAX_HEIGHTFIELD_SIDE
            and 2 <= cols <= _core.MAX_HEIGHTFIELD_SIDE
            and rows * cols <= _core.MAX_HEIGHTFIELD_SAMPLES
        ):
            _fail(
                path,
                where,
                f"'rows' and 'cols' must be integers from 2 to {_core.MAX_HEIGHTFIELD_SIDE}, "
                f"at most {_core.MAX_HEIGHTFIELD_SAMPLES} samples",
            )
        samples += rows * cols
        if samples > _core.MAX_TERRAIN_SAMPLES:
            _fail(path, where, f"the height fields have more than {_core.MAX_TERRAIN_SAMPLES} samples together")
        if not (isinstance(heights, list) and len(heights) == rows * cols and all(_is_time(x) for x in heights)):
            _fail(path, where, f"'heights' must be {rows} x {cols} finite numbers")


# the events' rows: t a finite time, i an integer, m a module index, s a string, n any number,
# i? an integer or null, or a tuple of the allowed values
_EVENT_ROWS = {
    "initial_connections": ("m", "i", "m", "i"),
    "connections": ("t", ("connect", "disconnect"), "m", "i", "m", "i"),
    "logs": ("t", "m", "s"),
    "faults": ("t", "m", "s", "s"),
    "learning": ("t", "m", "i", "i", "i", "n"),
    "rewards": ("t", "i?", "n"),
}


def _check_events(path: Path, events: dict, modules: int) -> None:
    ok = {
        "t": _is_time,
        "i": _is_int,
        "m": lambda v: _is_int(v) and 0 <= v < modules,
        "s": lambda v: isinstance(v, str),
        "n": _is_num,
        "i?": lambda v: v is None or _is_int(v),
    }
    for key, row in _EVENT_ROWS.items():
        rows = events.get(key)
        if not isinstance(rows, list):
            _fail(path, "events.json", f"missing list '{key}'")
        for k, r in enumerate(rows):
            if not (
                isinstance(r, list)
                and len(r) == len(row)
                and all(v in f if isinstance(f, tuple) else ok[f](v) for v, f in zip(r, row))
            ):
                _fail(
                    path,
                    f"events.json: {key}[{k}]",
                    f"expected [{', '.join(map(str, row))}] "
                    f"(t: time, m: module index of {modules}, i: integer, s: string, n: number), got {str(r)[:80]}",
                )
