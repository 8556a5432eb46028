# SPDX-License-Identifier: MIT
"""Run the fuzz harnesses (fuzz/harness.py), one after another, each in its own process:

    python -m fuzz.run --seconds 12                  # every harness for 12 s (CI: scripts/test.sh)
    python -m fuzz.run --runs 1000000 recording      # one harness for a million inputs

Each harness starts from seeds made here (the bundled robots, the legacy test files, the parameter
files, a small recording of a run) plus the corpus it grew before (OUT/NAME/corpus), with a
dictionary of the tokens the readers know. Exit status 1 if any harness found something (a crash,
an exception other than ussr's errors, an input slower than --timeout, memory over --rss-mb): the
input is in OUT/NAME/ as crash-*, timeout-* or oom-*; replay it with
``python -m fuzz.harness NAME OUT/NAME/crash-...``. One JSON line per harness (inputs, seconds,
findings) is printed and appended to --report if given.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HARNESSES = ("description", "legacy", "parameters", "recording", "wire")


def _seeds(name: str, folder: Path) -> None:
    """Write the harness's seed inputs into `folder`."""
    if name == "description":
        files = sorted((ROOT / "python" / "ussr" / "robots").glob("*.xml"))
        files += [ROOT / "tests" / "data" / f for f in ("quadruped_behaviour.xml", "mtran_behaviour.xml")]
    elif name == "legacy":
        files = sorted((ROOT / "tests" / "data").glob("legacy_*.xml"))
    elif name == "parameters":
        files = sorted((ROOT / "calibration" / "parameters").glob("*.toml"))
    elif name == "wire":
        return _wire_seeds(folder)
    else:
        return _recording_seeds(folder)
    for f in files:
        shutil.copy(f, folder / f.name)


def _recording_seeds(folder: Path) -> None:
    """Small recordings of test runs, as files (first byte odd) and as members (even)."""
    import zipfile

    import ussr
    from fuzz.members import MEMBERS, SEPARATOR

    with tempfile.TemporaryDirectory() as tmp:
        runs = {
            "snake": dict(controllers=False, seconds=0.2),
            "two-wheeler": dict(controllers=True, seconds=1.2),
        }  # with packets, logs and a connection
        for robot, o in runs.items():
            path = Path(tmp) / f"{robot}.rec"
            with ussr.Simulation(robot, seed=1, controllers=o["controllers"], record=path) as sim:
                sim.run(o["seconds"])
            data = path.read_bytes()
            (folder / f"{robot}-file").write_bytes(b"\x01" + data)
            with zipfile.ZipFile(path) as z:
                (folder / f"{robot}-members").write_bytes(b"\x00" + SEPARATOR.join(z.read(m) for m in MEMBERS))


def _wire_seeds(folder: Path) -> None:
    """Both sides of a session, encoded by the codec: a connector count, then frames."""
    from ussr._core import protocol as P

    atron = P.encode_atron_sensors(-1.5, 0.25, P.ATRON_ROTATING, 0b10000001, 0b10, 0b10000101, [3, -4, 90])
    near = P.encode_atron_sensors(3.14, 0.0, 0, 0, 0, 0xFF, [0, 0, 0], bytes(range(0, 255, 32)))
    mtran = P.encode_mtran_sensors(
        [0.5, -1.5], [0.1, -0.2], P.MTRAN_ROTATING_1, 0b1000, 0b10, 0b1, [3, -4, 85], bytes(range(40, 46))
    )
    seeds = {
        "simulator-atron": bytes([8])
        + P.encode_welcome(3, 8, 99, 0, P.FAMILY_ATRON, 8, 1, b"leg_fl", b"mode=table")
        + P.encode_tick(0, 2, atron)
        + P.encode_packet(7, b"N\x01")
        + P.encode_packet(P.CHANNEL_RADIO, b"reward")
        + P.encode_tick(10, 0, near)
        + P.encode_bye(),
        "simulator-mtran": bytes([6])
        + P.encode_welcome(0, 1, 7, 250, P.FAMILY_MTRAN, 6, 2, b"m0", b"")
        + P.encode_tick(250, 0, mtran)
        + P.encode_refuse(b"no module is waiting"),
        "controller": bytes([8])
        + P.encode_hello(P.ANY_MODULE, b"0123456789abcdef")
        + P.encode_sleep(100, 3)
        + P.encode_rotate_to(0, 1.5707964, -1)
        + P.encode_rotate_continuous(1, -0.5)
        + P.encode_stop(0)
        + P.encode_connect(2)
        + P.encode_disconnect(4)
        + P.encode_sense(1)
        + P.encode_send(P.CHANNEL_RADIO, b"hop=3")
        + P.encode_log(b"learner: q=0.5")
        + P.encode_bye(),
    }
    for name, data in seeds.items():
        (folder / name).write_bytes(data)


def _dictionary(name: str, path: Path) -> None:
    """The string literals of the reader's source (element, attribute, key and field names)."""
    if name == "wire":
        # each opcode, with the length field of its smallest frame
        from ussr._core import protocol as P

        path.write_text("".join(f'"\\x{e["payload"] + 1:02x}\\x00\\x{e["op"]:02x}"\n' for e in P.OPCODES))
        return
    if name == "recording":
        sources = [ROOT / "python" / "ussr" / "recording.py"]
        extra = [
            '"{"',
            '"}"',
            '"["',
            '"]"',
            '":"',
            '"\\x93NUMPY"',
            '"descr"',
            '"shape"',
            '"fortran_order"',
            '"<f4"',
            '"<f8"',
            '"<i2"',
            '"<i4"',
            '"PK\\x03\\x04"',
            '"PK\\x01\\x02"',
            '"PK\\x05\\x06"',
        ]
    else:
        sources = [
            ROOT / "cpp" / "ussr" / "src" / f
            for f in ("description.cpp", "legacy.cpp", "parameters.cpp", "xml_util.cpp", "module_types.cpp")
        ]
        extra = (
            [
                '"<"',
                '"</"',
                '"/>"',
                '">"',
                '"=\\""',
                '"<!--"',
                '"-->"',
                '"<![CDATA["',
                '"&amp;"',
                '"input.xml"',
                '"legacy_snake.xml"',
                '"p.toml"',
            ]
            if name != "parameters"
            else ['"["', '"]"', '" = "', '"[["', '"]]"', '"\\"\\"\\""', '"inf"', '"nan"', '"1e308"']
        )
    words = set()
    for src in sources:
        words |= set(re.findall(r'"([A-Za-z_][A-Za-z0-9_.-]{1,40})"', src.read_text(encoding="utf-8")))
    path.write_text("\n".join([*(f'"{w}"' for w in sorted(words)), *extra]) + "\n")


def _native_env(pkg: Path) -> dict:
    """The harness's environment for a core built by fuzz/native.sh: that package first, and its
    libFuzzer preloaded, so the core's coverage counters find their callbacks when it loads."""
    return {"PYTHONPATH": str(pkg.resolve()), "LD_PRELOAD": str((pkg / "libfuzzer.so").resolve())}


def run_one(
    name: str,
    out: Path,
    seconds: float | None,
    runs: int | None,
    timeout: float,
    rss_mb: int,
    native: Path | None = None,
) -> dict:
    work = out / name
    corpus, seeds = work / "corpus", work / "seeds"
    shutil.rmtree(seeds, ignore_errors=True)
    for d in (corpus, seeds):
        d.mkdir(parents=True, exist_ok=True)
    _seeds(name, seeds)
    _dictionary(name, work / "tokens.dict")
    before = {q.name for q in work.iterdir()}
    limit = [f"-max_total_time={int(seconds)}"] if seconds else []
    limit += [f"-runs={runs}"] if runs else []
    # the wire codec's native harness is C itself (fuzz/wire_fuzzer.c), beside the instrumented package
    program = (
        [str((native.parent / "wire_fuzzer").resolve())]
        if native and name == "wire"
        else [sys.executable, "-m", "fuzz.harness", name]
    )
    cmd = [
        *program,
        *limit,
        f"-timeout={int(timeout)}",
        f"-rss_limit_mb={rss_mb}",
        "-print_final_stats=1",
        f"-dict={work / 'tokens.dict'}",
        f"-artifact_prefix={work}/",
        str(corpus),
        str(seeds),
    ]
    t0 = time.monotonic()
    # each input is written to a file here: tmpfs when there is one, so that costs microseconds
    log = work / "last.log"  # libFuzzer's progress, as it runs
    with (
        tempfile.TemporaryDirectory(prefix="ussr-fuzz-", dir="/dev/shm" if Path("/dev/shm").is_dir() else None) as tmp,
        open(log, "w") as f,
    ):
        # (the C harness links its own libFuzzer and sanitizers: nothing to preload)
        env = {**os.environ, "USSR_FUZZ_WORK": tmp, **(_native_env(native) if native and name != "wire" else {})}
        p = subprocess.run(cmd, cwd=ROOT, stdout=f, stderr=subprocess.STDOUT, env=env)
    wall = time.monotonic() - t0
    output = log.read_text(errors="replace")
    m = re.search(r"stat::number_of_executed_units: (\d+)", output)
    new = sorted(q.name for q in work.iterdir() if q.name not in before)
    found = [n for n in new if n.startswith(("crash-", "timeout-", "oom-", "leak-"))]
    # an input that took over -report_slow_units but less than -timeout: kept for a look, not a failure
    # (on a shared machine a niced harness can be stalled for seconds; replay it to see)
    slow = [n for n in new if n.startswith("slow-unit-")]
    result = {
        "harness": name,
        "native": bool(native),
        "inputs": int(m.group(1)) if m else None,
        "seconds": round(wall, 1),
        "corpus": len(list(corpus.iterdir())),
        "exit": p.returncode,
        "findings": found,
        "slow": slow,
        "ok": p.returncode == 0 and not found,
    }
    if not result["ok"]:
        tail = [line for line in output.splitlines() if line.strip()][-25:]
        print(
            f"fuzz: {name}: FOUND SOMETHING (exit {p.returncode}); log in {work / 'last.log'}:\n  " + "\n  ".join(tail),
            file=sys.stderr,
        )
    return result


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m fuzz.run", description=__doc__.split("\n\n")[0])
    ap.add_argument("harness", nargs="*", choices=[[], *HARNESSES], help="harnesses to run (default: all)")
    ap.add_argument("--seconds", type=float, default=None, help="wall seconds per harness")
    ap.add_argument("--runs", type=int, default=None, help="inputs per harness")
    ap.add_argument("--timeout", type=float, default=10, help="seconds one input may take (default 10)")
    ap.add_argument("--rss-mb", type=int, default=2048, help="memory limit of a harness process (default 2048)")
    ap.add_argument("--out", type=Path, default=ROOT / "build" / "fuzz", help="corpora and findings (build/fuzz)")
    ap.add_argument("--report", type=Path, default=None, help="append one JSON line per harness here")
    ap.add_argument(
        "--native",
        type=Path,
        default=None,
        metavar="PKG",
        help="fuzz the core built with coverage counters by fuzz/native.sh (build/fuzz-clang/pkg)",
    )
    a = ap.parse_args(argv)
    if not a.seconds and not a.runs:
        ap.error("say how long: --seconds N and/or --runs N")
    ok = True
    for name in a.harness or HARNESSES:
        r = run_one(name, a.out, a.seconds, a.runs, a.timeout, a.rss_mb, a.native)
        print(json.dumps(r), flush=True)
        if a.report:
            with open(a.report, "a") as f:
                f.write(json.dumps(r) + "\n")
        ok &= r["ok"]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
