# SPDX-License-Identifier: MIT
"""One learning trial: a robot whose modules run the ``learner`` controller, a reward supervisor,
and the per-iteration log as a tidy table.

Everything a module knows reaches it through the SDK: its own joint, and the reward message the
supervisor broadcasts every T seconds (Eq. 5: horizontal centre-of-mass displacement over T).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field
from typing import Optional

import pyarrow as pa

from .. import _core
from . import log as learner_log
from .log import ACTION_NAMES, REPORT  # noqa: F401  (ACTION_NAMES: re-exported)
from ..reward import RewardSupervisor, planar_velocity, rotation  # noqa: F401  (re-exported)
from ..sim import Simulation
from ..robots import load

# learner actions (action mode)
HOME_STOP, RIGHT_ROTATE, LEFT_ROTATE = 0, 1, 2


@dataclass(frozen=True)
class TrialSpec:
    """Everything that defines one trial; its fields are stored with the results."""

    experiment: str
    robot: str  # bundled robot name or description path, or a generated robot
    strategy: str = "accelerated"  # normal | accelerated | random
    seed: int = 0
    minutes: float = 60.0  # simulated time
    period: float = 7.0  # learning iteration T [s]
    alpha: float = 0.1
    epsilon: float = 0.2
    explore: str = "any"  # any | other: what an exploring pick draws from (learner.c)
    q0: Optional[tuple] = None  # initial Q values (None: the initialisation phase)
    disabled_labels: tuple = ()  # modules with one of these labels stay at home
    fixed: tuple = ()  # ((module name, action), ...): fixed actions, no learning
    fixed_epsilon: float = 0.0  # how often a fixed module explores a random action instead (Sect. 6.8)
    mode: str = "action"  # action | table
    reward: str = "radio"  # radio | ir (Sect. 5.3)
    extra: str = ""  # further learner arguments
    world_preset: str = ""  # a named world preset (`<world preset>`, e.g. "ussr-ase"); "": the robot's own
    lose_at: float = 0.0  # Sect. 6.7: at this time [s] the modules labelled lose_label detach (0: never)
    lose_label: str = "lost"
    robot_params: tuple = ()  # ((name, value), ...) of a generated robot, e.g. (("legs", 12),)
    events: tuple = ()  # ((time [s], kind, target), ...): Sect. 6.6's EVENTS to the learners
    tags: tuple = field(default_factory=tuple)  # experiment-specific (key, value) pairs

    @property
    def key(self) -> str:
        """A file-name-safe identifier, unique within an experiment."""
        robot = self.robot.replace("/", "_").replace(".xml", "") + "".join(f"-{k}{v}" for k, v in self.robot_params)
        parts = [robot, self.strategy, f"s{self.seed}"]
        parts += [f"{k}{v}" for k, v in self.tags]
        return "-".join(parts)


def learner_args(spec: TrialSpec, labels, name: str) -> str:
    fixed = dict(spec.fixed)
    if name in fixed:
        # a fixed action: greedy (epsilon 0 unless asked) on an estimate that never moves (alpha 0)
        q = ["0"] * 3
        q[fixed[name]] = "1"
        return f"strategy=normal alpha=0 epsilon={spec.fixed_epsilon:g} q0={','.join(q)}"
    args = [
        f"strategy={spec.strategy}",
        f"alpha={spec.alpha:g}",
        f"epsilon={spec.epsilon:g}",
        f"mode={spec.mode}",
        f"reward={spec.reward}",
        f"period_ms={int(round(spec.period * 1000))}",
    ]
    if spec.explore != "any":
        # only when not the learner's default: the argument string has 127 bytes (USSR_MAX_ARGS)
        args.append(f"explore={spec.explore}")
    if spec.q0 is not None:
        args.append("q0=" + ",".join(f"{v:g}" for v in spec.q0))
    if any(label in spec.disabled_labels for label in labels):
        args.append("disabled=1")
    if spec.extra:
        args.append(spec.extra)
    return " ".join(args)


# what the supervisor tells the learners at an event (learner.c): kind -> (message, to whom)
EVENTS = {
    "reconfigure": b"C",  # every module: learning stops, the robot does its reconf script, learning goes on
    "fault": b"F",  # the target modules stop off home and learn no more...
    "reactivate": b"A",  # ...until this
    "reverse": b"V",  # the target modules' two rotations swap (Sect. 6.8's regressing controller)
}


def event_targets(model, kind: str, target: str) -> list[int]:
    """The modules an event goes to: every module for a reconfiguration, else those named or labelled
    `target`."""
    if kind not in EVENTS:
        raise ValueError(f"unknown trial event '{kind}' (known: {', '.join(EVENTS)})")
    if kind == "reconfigure":
        return list(range(len(model.modules)))
    hit = [i for i, m in enumerate(model.modules) if m.name == target or target in m.labels]
    if not hit:
        raise ValueError(f"trial event '{kind}': no module is named or labelled '{target}'")
    return hit


def trial_events(spec: TrialSpec, model, sup: RewardSupervisor) -> list:
    """[(time, action)] of the spec's events and module loss, in time order."""
    out = []
    if spec.lose_at > 0:
        lost = [i for i, m in enumerate(model.modules) if spec.lose_label in m.labels]
        if not lost:
            raise ValueError(f"trial {spec.key}: no module of {spec.robot} has the label '{spec.lose_label}'")
        out.append((spec.lose_at, lambda: sup.lose(lost)))
    for at, kind, target in spec.events:
        to = event_targets(model, kind, target)
        out.append((float(at), lambda to=to, msg=EVENTS[kind]: [sup.sim.send_to(m, msg) for m in to]))
    return sorted(out, key=lambda e: e[0])


def build_model(spec: TrialSpec, firmware: bool = False):
    """The trial's robot with the learner in every module; `firmware` runs each learner as
    ATmega128 firmware in the loop (docs/firmware.md) instead of a host process."""
    model = load(spec.robot, **dict(spec.robot_params))
    modules = list(model.modules)
    for m in modules:
        m.controller = "fil:learner" if firmware else "learner"
        m.controller_args = learner_args(spec, m.labels, m.name)
        m.behaviour = ""
    model.modules = modules
    if spec.world_preset:
        _core.apply_world_preset(model.world, spec.world_preset, model.params)
        _core.validate(model)
    return model


def parameters_hash(model) -> str:
    """SHA-256 of every model number a run used: the parameters' keys and the model's world settings."""
    p = model.params
    numbers = {k: p.get(k) for k in p.keys()}
    w = model.world
    numbers.update(
        {
            f"model.world.{k}": getattr(w, k)
            for k in dir(w)
            if not k.startswith("_") and isinstance(getattr(w, k), (int, float))
        }
    )
    numbers["model.world.ground"] = (w.ground.name, w.ground.friction)
    text = json.dumps(numbers, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def provenance(model) -> dict:
    """What made a trial: the package version, the commit the core was built from, the parameters' hash."""
    return {"version": _core.__version__, "build": _core.build_id, "parameters_sha256": parameters_hash(model)}


def run_trial(spec: TrialSpec, record: Optional[str] = None) -> pa.Table:
    """Run one trial and return its tidy per-iteration table (one row per iteration, module and
    table row), with the spec in the table's metadata. `record` names a file to record the trial into
    (docs/recording.md), rewards included."""
    model = build_model(spec)
    with Simulation(model, seed=spec.seed, record=record) as sim:
        sup = RewardSupervisor(sim, spec.period, spec.reward)
        sim.every(spec.period, sup)
        end = spec.minutes * 60.0
        for at, deliver in trial_events(spec, model, sup):
            if at < end:
                # run() calls the supervisor at `at` before it returns: the iteration that ends there is
                # rewarded as it was, the next ones after the event
                sim.run(at - sim.time)
                deliver()
        sim.run(end - sim.time)
        names = [m.name for m in sim.modules]
        labels = [" ".join(m.labels) for m in model.modules]
        logs = [(e.module, e.text) for e in sim.logs]
        # the learners' own reports ("learner: reconfigured", "learner: fault", ...), with their times
        notes = [(round(e.time, 3), e.module, e.text) for e in sim.logs if e.text.startswith(REPORT)]
        faults = [e.text for e in sim.faults]
    if faults:
        raise RuntimeError(f"trial {spec.key}: controller faults: {faults[:3]}")
    rewards = {k: (t, r) for k, t, r in sup.records}
    tilts = dict(zip((k for k, *_ in sup.records), sup.tilts))
    cols = {
        c: []
        for c in ("iteration", "time", "reward", "module", "name", "labels", "row", "joint", "action", "q", "tilt")
    }
    for module, text in logs:
        line = learner_log.parse(text)
        if line is None:
            continue
        k = line.iteration
        t, r = rewards.get(k, (0.0, 0.0))
        cols["iteration"].append(k)
        cols["time"].append(t)
        cols["reward"].append(r)
        cols["module"].append(module)
        cols["name"].append(names[module])
        cols["labels"].append(labels[module])
        cols["row"].append(line.row)
        cols["joint"].append(line.joint)
        cols["action"].append(line.action)
        cols["q"].append(line.q)
        cols["tilt"].append(None)  # null, not NaN: tables with NaN never compare equal
    # the reward trace itself, one row per iteration with module -1, so disabled-only robots keep it
    for k, (t, r) in rewards.items():
        for c, v in zip(cols, (k, t, r, -1, "", "", 0, 0, -1, [], tilts.get(k))):
            cols[c].append(v)
    table = pa.table(
        {
            "iteration": pa.array(cols["iteration"], pa.int32()),
            "time": pa.array(cols["time"], pa.float64()),
            "reward": pa.array(cols["reward"], pa.float64()),
            "module": pa.array(cols["module"], pa.int16()),
            "name": pa.array(cols["name"], pa.string()),
            "labels": pa.array(cols["labels"], pa.string()),
            "row": pa.array(cols["row"], pa.int8()),
            "joint": pa.array(cols["joint"], pa.int8()),  # M-TRAN: the actuator whose table the row is
            "action": pa.array(cols["action"], pa.int8()),
            "q": pa.array(cols["q"], pa.list_(pa.float32())),
            "tilt": pa.array(cols["tilt"], pa.float32()),  # the reward rows: the robot's tilt [deg] (fall-over)
        }
    )
    table = with_setting_columns(table, spec)
    meta = {k: json.dumps(v) for k, v in asdict(spec).items()}
    meta["provenance"] = json.dumps(provenance(model))
    meta["notes"] = json.dumps(notes)
    return table.replace_schema_metadata({("ussr." + k).encode(): v.encode() for k, v in meta.items()})


# the spec's settings that become columns of a trial table, so a folder of trials reads as one table
# (column name: spec field; the reward's mode would clash with the reward column)
SETTING_COLUMNS = {
    "experiment": "experiment",
    "robot": "robot",
    "strategy": "strategy",
    "seed": "seed",
    "minutes": "minutes",
    "period": "period",
    "alpha": "alpha",
    "epsilon": "epsilon",
    "explore": "explore",
    "mode": "mode",
    "reward_mode": "reward",
    "world_preset": "world_preset",
    "key": "key",
}


def with_setting_columns(table: pa.Table, spec: TrialSpec) -> pa.Table:
    """The table with the spec's settings (and its tags, as tag_NAME) as constant columns; columns it
    has already are left as they are."""
    values = {column: getattr(spec, field) for column, field in SETTING_COLUMNS.items()}
    values.update({f"tag_{k}": str(v) for k, v in spec.tags})
    for name, v in values.items():
        if name in table.column_names:
            continue
        typ = pa.string() if isinstance(v, str) else pa.int64() if isinstance(v, int) else pa.float64()
        table = table.append_column(
            name,
            pa.array([v] * table.num_rows, typ).dictionary_encode()
            if typ == pa.string()
            else pa.array([v] * table.num_rows, typ),
        )
    return table
