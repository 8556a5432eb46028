# SPDX-License-Identifier: MIT
"""Command line: ``ussr`` (a command group) and ``ussr-run`` (= ``ussr run``)."""

from __future__ import annotations

import argparse
import json
import platform
import signal
import sys
import time
from pathlib import Path
from typing import Optional, Sequence

from . import _core
from .calibration.cli import add_calibrate_parser
from .errors import ControllerError, Error
from .firmware.cli import add_compile_parser
from .robots import bundled_robots, find_description, generate
from .sim import PROFILE_STAGES, Simulation
from .steering import save_steering
from .viewer.commands import add_subcommands as add_viewer_commands
from .viewer.commands import camera_arg


def _progress_bar(enabled: bool, after: float = 2.0):
    """A one-line progress bar on stderr, drawn once a run has taken more than `after` wall seconds."""
    if not enabled:
        return None
    start = time.perf_counter()

    def draw(t: float, end: float) -> None:
        if time.perf_counter() - start < after:
            return
        frac = 1.0 if end <= 0 else min(1.0, t / end)
        bar = "#" * int(frac * 30)
        sys.stderr.write(f"\r[{bar:<30}] {frac * 100:5.1f}%  t = {t:7.2f} / {end:.2f} s")
        if frac >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return draw


class _EventPrinter:
    """Print controller logs (if wanted) and faults on stderr, with simulated time and module name."""

    def __init__(self, show_logs: bool):
        self.show_logs = show_logs
        self.names: list[str] = []

    def __call__(self, e: _core.HostEvent) -> None:
        if e.kind == _core.HostEventKind.log:
            if self.show_logs:
                name = self.names[e.module] if 0 <= e.module < len(self.names) else str(e.module)
                print(f"[{e.time:9.3f} s] {name}: {e.text}", file=sys.stderr)
        elif e.fault or e.kind == _core.HostEventKind.refused:
            print(f"ussr-run: warning: t = {e.time:.3f} s: {e.text}", file=sys.stderr)


def run_description(
    description: str,
    duration: Optional[float],
    seed: Optional[int],
    progress: bool,
    controllers: bool = True,
    extern: bool = False,
    strict: bool = False,
    endpoint: Optional[str] = None,
    turn_timeout: float = 5.0,
    show_logs: bool = True,
    legs: Optional[int] = None,
    record: Optional[str] = None,
    profile: bool = False,
    token: Optional[str] = None,
    view: bool = False,
    open_browser: Optional[bool] = None,
    realtime: Optional[str] = None,
    paused: bool = False,
    port: int = 0,
    camera=None,
    steer: Optional[str] = None,
    steer_log: Optional[str] = None,
) -> dict:
    """Run a description headless and return the summary as a dict. `legs` sizes a generated millipede;
    `record` names a recording file to write (docs/recording.md); `profile` adds where the wall time went
    (Simulation.profile) under "profile". `view` serves a live view (docs/viewing.md: `paused`, `port`,
    `camera`, `open_browser`); `realtime` is a factor or "max" (default: 1 with a view, else "max");
    `steer` replays a steering log, `steer_log` writes the actions applied."""
    model = generate(description, legs=legs)  # None unless a generated robot ("millipede")
    path = find_description(description) if model is None else model.source
    if duration is not None and duration <= 0:
        raise ValueError(f"--duration must be positive, got {duration}")
    pace = _realtime(realtime, view)
    printer = _EventPrinter(show_logs)
    source = path if model is None else model
    with Simulation(
        source,
        seed=seed,
        controllers=controllers,
        extern=extern,
        strict=strict,
        endpoint=endpoint,
        turn_timeout=turn_timeout,
        token=token,
        on_event=printer,
        record=record,
    ) as sim:
        printer.names = [m.name for m in sim.modules]
        try:
            if steer is not None:
                sim.steer(steer)
            if view:
                sim.view(port=port, paused=paused, open_browser=open_browser, camera=camera)
            sim.realtime = pace
            summary = _run_and_summarise(sim, path, sim.model.duration if duration is None else duration, progress)
        finally:
            if steer_log is not None:  # also after Ctrl-C: the actions so far replay the run so far
                save_steering(steer_log, sim.steering)
        summary["steering"] = len(sim.steering)
        if profile:
            summary["profile"] = sim.profile()
    if record is not None:
        summary["recording"] = str(record)
    return summary


def _realtime(text: Optional[str], view: bool) -> Optional[float]:
    """--realtime: a factor, or "max" for as fast as possible; unset: real time with a view."""
    if text is None:
        return 1.0 if view else None
    if str(text).lower() == "max":
        return None
    try:
        f = float(text)
    except ValueError:
        f = float("nan")
    if not 0 < f <= 1000:
        raise ValueError(f"--realtime must be a factor in (0, 1000] or 'max', got {text!r}")
    return f


def _run_and_summarise(sim: Simulation, path, end: float, progress: bool) -> dict:
    com0 = sim.center_of_mass
    t0 = time.perf_counter()
    sim.run(end, progress=_progress_bar(progress and sys.stderr.isatty()))
    wall = time.perf_counter() - t0
    com1 = sim.center_of_mass
    disp = float(((com1[:2] - com0[:2]) ** 2).sum() ** 0.5)
    stats = sim.world.stats()
    counters = [m.counters for m in sim.modules if m.counters is not None]
    return {
        "description": str(path),
        "modules": len(sim.modules),
        "seed": sim.seed,
        "dt": sim.dt,
        "steps": stats.steps,
        "sim_time": sim.time,
        "wall_time": wall,
        "realtime_factor": sim.time / wall if wall > 0 else float("inf"),
        "center_of_mass": {"start": [float(v) for v in com0], "end": [float(v) for v in com1]},
        "displacement": disp,
        "velocity": disp / sim.time if sim.time > 0 else 0.0,
        "bodies": stats.bodies,
        "contacts_total": stats.contacts_total,
        "ode_messages": stats.ode_messages,
        "state_hash": f"{sim.state_hash():016x}",
        "controllers": sum(1 for m in sim.modules if sim.host is not None and sim.host.has_controller(m.index)),
        "controller_faults": [e.text for e in sim.faults],
        "packets": {k: sum(getattr(c, k) for c in counters) for k in ("sent", "received", "dropped")},
        "machine": f"{platform.node()} {platform.machine()} python {platform.python_version()}",
        "ussr_version": _core.__version__,
    }


def _print_summary(s: dict) -> None:
    a, b = s["center_of_mass"]["start"], s["center_of_mass"]["end"]
    fmt = lambda v: "(" + ", ".join(f"{x:.3f}" for x in v) + ")"  # noqa: E731
    print(f"{s['description']}: {s['modules']} modules, seed {s['seed']}")
    print(
        f"  simulated {s['sim_time']:.2f} s in {s['wall_time']:.2f} s wall "
        f"({s['realtime_factor']:.1f}x real time, {s['steps']} steps of {s['dt'] * 1000:.1f} ms)"
    )
    print(f"  centre of mass {fmt(a)} -> {fmt(b)} m")
    print(f"  moved {s['displacement'] * 100:.1f} cm horizontally ({s['velocity'] * 100:.2f} cm/s)")
    if s["controllers"]:
        p = s["packets"]
        print(
            f"  {s['controllers']} controllers, {len(s['controller_faults'])} faults; packets sent {p['sent']}, "
            f"received {p['received']}, dropped {p['dropped']}"
        )
    if "recording" in s:
        print(f"  recorded to {s['recording']} (replay: ussr view {s['recording']})")
    if s.get("steering"):
        print(f"  {s['steering']} steering actions")
    if "profile" in s:
        print(format_profile(s["profile"]))


def format_profile(p: dict) -> str:
    """Simulation.profile() as a table: seconds, share of the wall time, microseconds per step."""
    steps = max(p["steps"], 1.0)
    lines = [
        f"  wall time by stage ({p['wall']:.3f} s in run(), {int(p['steps'])} steps, {int(p['turns'])} "
        f"controller turns):",
        f"    {'stage':<12} {'s':>9} {'share':>7} {'us/step':>9}",
    ]
    for k in PROFILE_STAGES:
        share = p[k] / p["wall"] if p["wall"] > 0 else 0.0
        lines.append(f"    {k:<12} {p[k]:9.3f} {share:7.1%} {p[k] / steps * 1e6:9.1f}")
    return "\n".join(lines)


def _add_run_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("description", help="description file (.xml), or the name of a bundled robot")
    p.add_argument("--duration", type=float, default=None, help="simulated seconds (default: the description's)")
    p.add_argument("--seed", type=int, default=None, help="random seed (default: the description's)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the summary")
    p.add_argument("--quiet", action="store_true", help="no progress bar and no controller log lines")
    p.add_argument("--no-controllers", action="store_true", help="ignore the controllers the description names")
    p.add_argument(
        "--extern",
        action="store_true",
        help="do not start controllers; wait for externally started ones to connect (each "
        "with the USSR_TOKEN printed for its module)",
    )
    p.add_argument(
        "--token",
        default=None,
        help="with --extern: the one USSR_TOKEN every external controller gives (default: a random "
        "token per module, printed)",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="fail the run (exit 3) when a controller exits, crashes, hangs or sends a bad packet",
    )
    p.add_argument(
        "--endpoint",
        default=None,
        help="controller socket: unix:PATH or tcp:HOST:PORT (default: a private Unix socket; "
        "tcp::PORT listens on 127.0.0.1 only)",
    )
    p.add_argument(
        "--turn-timeout",
        type=float,
        default=5.0,
        help="CPU seconds a controller may use for one turn before it is killed as hung (wall "
        "seconds for --extern controllers; default 5)",
    )
    p.add_argument(
        "--legs",
        type=int,
        default=None,
        help="legs of the generated robot 'millipede': 4 to 36 in steps of 4 (default 16)",
    )
    p.add_argument(
        "--record",
        default=None,
        metavar="FILE",
        help="record the run (25 frames per simulated second) for 'ussr view' and 'ussr render'",
    )
    p.add_argument(
        "--profile",
        action="store_true",
        help="also print where the wall time went: collision, solver, the core, controllers, "
        "recording, logging, Python",
    )
    g = p.add_argument_group("watching and steering (docs/viewing.md)")
    g.add_argument(
        "--view",
        action="store_true",
        help="watch and steer the run live in a browser: serves a page on 127.0.0.1 and prints its URL",
    )
    g.add_argument("--no-browser", action="store_true", help="with --view: do not open a browser, only print the URL")
    g.add_argument("--paused", action="store_true", help="with --view: start paused (press Play on the page)")
    g.add_argument("--port", type=int, default=0, help="with --view: the port (default: a free one)")
    g.add_argument(
        "--camera",
        type=camera_arg,
        default=None,
        metavar="AZ,EL[,ZOOM]",
        help="with --view: camera azimuth and elevation [deg] and zoom (default -120,30,1)",
    )
    g.add_argument(
        "--realtime",
        nargs="?",
        const="1",
        default=None,
        metavar="FACTOR",
        help="run at FACTOR times real time (default 1; 'max': as fast as possible, the default "
        "without --view); pacing only sleeps between steps",
    )
    g.add_argument(
        "--steer",
        default=None,
        metavar="FILE",
        help="replay the steering actions of FILE (from --steer-log) at their simulated times",
    )
    g.add_argument(
        "--steer-log",
        default=None,
        metavar="FILE",
        help="write the steering actions applied in this run to FILE (JSON), for --steer",
    )


def _cmd_run(args: argparse.Namespace) -> int:
    if not args.view:
        given = [o for o, v in (("--paused", args.paused), ("--port", args.port), ("--camera", args.camera)) if v]
        if given:
            raise ValueError(f"{', '.join(given)} only apply with --view")
    summary = run_description(
        args.description,
        args.duration,
        args.seed,
        progress=not args.quiet,
        controllers=not args.no_controllers,
        extern=args.extern,
        strict=args.strict,
        endpoint=args.endpoint,
        turn_timeout=args.turn_timeout,
        show_logs=not args.quiet,
        legs=args.legs,
        record=args.record,
        profile=args.profile,
        token=args.token,
        view=args.view,
        open_browser=False if args.no_browser else None,
        realtime=args.realtime,
        paused=args.paused,
        port=args.port,
        camera=args.camera,
        steer=args.steer,
        steer_log=args.steer_log,
    )
    if args.json:
        print(json.dumps(summary))
    else:
        _print_summary(summary)
    return 0


def _cmd_robots(args: argparse.Namespace) -> int:
    rows = [("robot", "modules", "family", "controllers", "file")]
    for name, path in bundled_robots().items():
        model = _core.load_description(str(path))
        families = sorted(
            {"M-TRAN" if m.type.upper().replace("-", "").startswith("MTRAN") else "ATRON" for m in model.modules}
        )
        with_ctrl = sum(1 for m in model.modules if m.controller)
        rows.append(
            (
                name,
                str(len(model.modules)),
                "/".join(families),
                f"{with_ctrl} of {len(model.modules)}" if with_ctrl else "none",
                path.name,
            )
        )
    rows.append(("millipede", "2.5 per leg", "ATRON", "none", "generated: --legs 4 to 36 (default 16)"))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip())
    return 0


def _cmd_experiment(args: argparse.Namespace) -> int:
    from .learning.report import json_safe  # heavy imports (pyarrow, matplotlib) only here
    from .experiments.reproduce import run_experiment

    out = Path(args.out or f"results/{args.name}{'-quick' if args.quick else ''}")
    r = run_experiment(
        args.name,
        out,
        quick=args.quick,
        trials=args.trials,
        minutes=args.minutes,
        seed=args.seed,
        world_preset=args.world_preset,
        workers=args.workers,
        scheduler=args.scheduler,
        retries=args.retries,
        progress=not args.no_progress,
        record=args.record_trials,
        command="ussr " + " ".join(args.argv),
        replace=args.replace,
        analyse_only=args.analyse_only,
    )
    print(json.dumps(json_safe({k: r[k] for k in ("experiment", "out", "trials", "summary")}), allow_nan=False))
    return 0 if r["trials"] == r["planned"] else 1


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from .experiments.reproduce import reproduce

    out = Path(args.out or ("results/reproduce-quick" if args.quick else "results/reproduce"))
    only = [s.strip() for s in args.only.split(",")] if args.only else None
    rows = reproduce(
        out,
        quick=args.quick,
        only=only,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=not args.no_progress,
        command="ussr " + " ".join(args.argv),
    )
    ran = [r for r in rows if "trials" in r]
    print(
        json.dumps(
            {"out": str(out), "index": str(out / "index.md"), "sections": {r["section"]: r["trials"] for r in ran}}
        )
    )
    return 0 if all(r["trials"] == r["planned"] for r in ran) else 1


def _cmd_sweep(args: argparse.Namespace) -> int:
    from . import sweeps  # heavy imports (Dask, pyarrow) only here

    sweep = sweeps.load_sweep(args.spec)
    specs = sweep.trial_specs()
    out = Path(args.out or f"results/{sweep.experiment}")
    paths, failed = sweeps.run(
        specs,
        out,
        scheduler=args.scheduler,
        workers=args.workers,
        retries=args.retries,
        progress=not args.no_progress,
        sweep=sweep.as_dict(),
        record=args.record_trials,
        replace=args.replace,
    )
    (out / "report.md").write_text(sweeps.summarise(sweep, paths, failed, "ussr " + " ".join(args.argv)))
    print(
        json.dumps(
            {
                "sweep": sweep.experiment,
                "out": str(out),
                "trials": len(specs),
                "done": len(paths),
                "failed": len(failed),
            }
        )
    )
    return 0 if len(paths) == len(specs) else 1


def _add_backend_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run on the Dask scheduler at ADDRESS (host:port) instead of a local cluster",
    )
    p.add_argument("--retries", type=int, default=2, help="reruns of a trial whose worker died (default: 2)")
    p.add_argument("--out", default=None, help="results directory (default: results/NAME)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--record-trials",
        action="store_true",
        help="record every trial into OUT/recordings/KEY.rec (for ussr view / render)",
    )
    p.add_argument(
        "--replace",
        action="store_true",
        help="move trials of other settings already in OUT aside into OUT/replaced-DATE/ (else refused)",
    )


def _terminate(signum, frame):
    # SIGTERM unwinds like Ctrl-C, so controller processes and sockets are cleaned up
    raise KeyboardInterrupt


def _guarded(prog: str, fn, args: argparse.Namespace) -> int:
    # the CLI turns every expected failure into one line and a non-zero exit code
    signal.signal(signal.SIGTERM, _terminate)
    try:
        return fn(args)
    except ControllerError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 3
    except Error as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    except (ValueError, LookupError, OSError) as e:  # LookupError: IndexError and KeyError
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130


def _join_negative_values(argv: list, options: Sequence[str]) -> list:
    """`--view -60,25` as `--view=-60,25`: argparse reads a value that starts with '-' as an option
    unless it is a plain number."""
    out = []
    for a in argv:
        if out and out[-1] in options and a[:1] == "-" and a[1:2].isdigit():
            out[-1] = f"{out[-1]}={a}"
        else:
            out.append(a)
    return out


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point of ``ussr``."""
    parser = argparse.ArgumentParser(prog="ussr", description="Unified Simulator for Self-Reconfigurable Robots")
    parser.add_argument("--version", action="version", version=f"ussr {_core.__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    p_run = sub.add_parser("run", help="run a description headless and print a summary")
    _add_run_arguments(p_run)
    p_run.set_defaults(fn=_cmd_run)
    p_robots = sub.add_parser("robots", help="list the bundled robots")
    p_robots.set_defaults(fn=_cmd_robots)
    p_exp = sub.add_parser("experiment", help="run one of the paper's experiments (see docs/REPRODUCTION.md)")
    p_exp.add_argument("name", help="experiment name")
    p_exp.add_argument("--trials", type=int, default=None, help="trials per setting (default: the experiment's)")
    p_exp.add_argument("--minutes", type=float, default=None, help="simulated minutes per trial")
    p_exp.add_argument("--seed", type=int, default=1, help="seed of the first trial (trial k uses seed + k)")
    p_exp.add_argument("--quick", action="store_true", help="the short version (CI)")
    p_exp.add_argument(
        "--world-preset",
        default="",
        metavar="NAME",
        help="run every trial with this world preset (e.g. ussr-ase: USSR's settings of the paper's runs)",
    )
    _add_backend_arguments(p_exp)
    p_exp.add_argument(
        "--analyse-only",
        action="store_true",
        help="run nothing: analyse the trials already in OUT (a partial run's results)",
    )
    p_exp.set_defaults(fn=_cmd_experiment)
    p_rep = sub.add_parser("reproduce", help="run every experiment of the paper into one results tree with an index")
    p_rep.add_argument("--out", default=None, help="results directory (default: results/reproduce)")
    p_rep.add_argument("--quick", action="store_true", help="the short version of every section (minutes, for CI)")
    p_rep.add_argument("--only", default=None, metavar="SECTIONS", help="comma-separated sections, e.g. 6.1,6.3")
    p_rep.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p_rep.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run on the Dask scheduler at ADDRESS (host:port) instead of a local cluster",
    )
    p_rep.add_argument("--no-progress", action="store_true", help="no progress bar")
    p_rep.set_defaults(fn=_cmd_reproduce)
    add_compile_parser(sub)
    p_sweep = sub.add_parser("sweep", help="run a grid of trial settings on Dask (see docs/sweeps.md)")
    p_sweep.add_argument("spec", help="sweep spec (TOML)")
    _add_backend_arguments(p_sweep)
    p_sweep.set_defaults(fn=_cmd_sweep)
    add_viewer_commands(sub)  # view, render
    add_calibrate_parser(sub)  # calibrate
    argv = _join_negative_values(list(sys.argv[1:] if argv is None else argv), ("--view", "--camera"))
    args = parser.parse_args(argv)
    args.argv = argv
    return _guarded("ussr", args.fn, args)


def run_main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point of ``ussr-run``."""
    parser = argparse.ArgumentParser(prog="ussr-run", description="Run a robot description headless.")
    _add_run_arguments(parser)
    args = parser.parse_args(_join_negative_values(list(sys.argv[1:] if argv is None else argv), ("--camera",)))
    return _guarded("ussr-run", _cmd_run, args)


if __name__ == "__main__":
    sys.exit(main())
