# SPDX-License-Identifier: MIT
"""One small simulated setup per calibration target, each measuring what the hardware test would.

Every scenario builds its robot through the description format (``ussr.parse_description``) and
drives it through the public API (``Simulation``, ``World``, ``Comm``). It takes the parameters to
build the module types with (``None``: the calibrated ones embedded in the core) and returns a
``Measurement``. ``SCENARIOS`` maps the names used by ``calibration/targets/*.toml`` to them.
"""

from __future__ import annotations

import contextlib
import math
import re
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np

from .. import _core
from ..sim import Simulation

Series = Tuple[List[float], List[float]]
_PIN = ' pin="north"'


@dataclass
class Measurement:
    """What a scenario measured: the value compared with the target, curves for plots, a note."""

    value: float
    series: Dict[str, Series] = field(default_factory=dict)
    note: str = ""


#: world settings every scenario's model gets on top of its own (``world_settings``)
_WORLD_OVERRIDES: Dict[str, float] = {}


@contextlib.contextmanager
def world_settings(**settings):
    """Run scenarios with these WorldConfig fields set (e.g. ``direct_max_rows=0, solver_iterations=60``),
    for comparing solver settings on the targets; a scenario's own world attributes still win."""
    saved = dict(_WORLD_OVERRIDES)
    _WORLD_OVERRIDES.update(settings)
    try:
        yield
    finally:
        _WORLD_OVERRIDES.clear()
        _WORLD_OVERRIDES.update(saved)


def _apply_world(model: _core.Model, params: Optional[_core.Parameters], given: str = "") -> None:
    """The world keys of params (unless the description's world sets them), then the overrides."""
    if params is not None:
        described = _core.WorldConfig(model.world)  # the world is part of the params: keep what the scenario set
        model.params = params
        for name in ("rigid", "shape", "ground") + tuple(
            f.key[6:] for f in _core.parameter_fields() if f.key.startswith("world.") and f"{f.key[6:]}=" in given
        ):
            setattr(model.world, name, getattr(described, name))
        if "friction=" not in given:
            model.world.ground.friction = params.get(f"material.{model.world.ground.name}.friction")
    for name, value in _WORLD_OVERRIDES.items():
        if f"{name}=" not in given:
            setattr(model.world, name, value)
    _core.validate(model)


def robot_model(
    modules: str, world: str = "", robot: str = "", comm: str = "", params: Optional[_core.Parameters] = None
) -> _core.Model:
    """A model from description-format module lines; with params, its module types and world settings
    (and its ground material's friction) come from those parameters, unless the world sets them."""
    xml = f'<ussr version="1"><world {world}/>{comm}<robot {robot}>{modules}</robot></ussr>'
    model = _core.parse_description(xml, "<calibration scenario>")
    _apply_world(model, params, world)
    return model


def _sim(model: _core.Model) -> Simulation:
    return Simulation(model, seed=1, controllers=False)


def _record(sim: Simulation, duration: float, fn: Callable[[], float], every: int = 4) -> Series:
    """Step for duration [s], sampling fn() every few steps."""
    t, y = [sim.time], [fn()]
    for _ in range(int(round(duration / sim.dt / every))):
        sim.step(every)
        t.append(sim.time)
        y.append(fn())
    return t, y


def _settle(sim: Simulation, m: int, limit: float, j: int = 0) -> float:
    """Step until joint j of module m has stopped (or limit [s] passed); the time taken [s]."""
    t0 = sim.time
    while sim.world.is_rotating(m, j) and sim.time - t0 < limit:
        sim.step(1)
    return sim.time - t0


# ---- ATRON: motor -------------------------------------------------------------------------------


def free_rotation(params=None) -> Measurement:
    """A free module, gravity off: four 90 degree rotate steps; the time of the full turn [s]."""
    sim = _sim(robot_model('<module cell="0 0 0"/>', world='gravity="0"', params=params))
    t, y = [0.0], [0.0]
    unwrap = 0.0
    for k in range(1, 5):
        sim.world.rotate_to(0, k * math.pi / 2, _core.Direction.positive)
        t0 = sim.time
        while sim.world.is_rotating(0) and sim.time - t0 < 5.0:
            sim.step(2)
            a = sim.world.joint_angle(0)
            while a + unwrap < y[-1] - math.pi:
                unwrap += 2 * math.pi
            t.append(sim.time)
            y.append(a + unwrap)
    done = abs(math.remainder(sim.world.joint_angle(0), 2 * math.pi)) < 0.02
    return Measurement(
        sim.time if done else math.inf,
        {"joint angle [deg]": (t, list(np.degrees(y)))},
        "" if done else "the turn did not finish",
    )


def step_90(params=None) -> Measurement:
    """A free module, gravity off: one 90 degree step; its time [s]."""
    sim = _sim(robot_model('<module cell="0 0 0"/>', world='gravity="0"', params=params))
    sim.world.rotate_to(0, math.pi / 2)
    return Measurement(_settle(sim, 0, 5.0))


def lift_chain(n_lifted: int, params=None) -> Simulation:
    """USSR's torque test bench: a root module pinned by its north half, n modules held out
    horizontally on its south half (a straight chain in the lattice), 1 m above the ground."""
    mods = "".join(f'<module name="m{i}" cell="{i} {i} 0"{_PIN if i == 0 else ""}/>' for i in range(n_lifted + 1))
    return _sim(robot_model(mods, robot='offset="0 0 1" rest="none"', params=params))


def _lift(n_lifted: int, params, hold: float = 0.0, steps: int = 1):
    """Lift n modules by `steps` 90 degree steps (then hold); (sim, series, reached each step)."""
    sim = lift_chain(n_lifted, params)
    series_t, series_y, reached = [0.0], [0.0], []
    unwrap = 0.0
    for k in range(1, steps + 1):
        sim.world.rotate_to(0, k * math.pi / 2, _core.Direction.positive)
        t, y = _record(sim, 4.0, lambda: sim.world.joint_angle(0))
        for tt, a in zip(t[1:], y[1:]):
            while a + unwrap < series_y[-1] - math.pi:
                unwrap += 2 * math.pi
            series_t.append(tt)
            series_y.append(a + unwrap)
        reached.append(abs(math.remainder(sim.world.joint_angle(0) - k * math.pi / 2, 2 * math.pi)) < math.radians(2))
    if hold > 0:
        t, y = _record(sim, hold, lambda: sim.world.joint_angle(0), every=20)
        series_t += t[1:]
        series_y += [a + unwrap for a in y[1:]]
    return sim, (series_t, list(np.degrees(series_y))), reached


def double_lift(params=None) -> Measurement:
    """torqueTest: the root turns a full 360 degrees in four 90 degree steps lifting two modules (1 = done)."""
    sim, series, reached = _lift(2, params, steps=4)
    return Measurement(float(all(reached)), {"joint angle [deg]": series}, f"steps reached: {sum(reached)} of 4")


def triple_lift(params=None) -> Measurement:
    """Three modules held out: the angle the root reaches in 6 s of a 90 degree lift [deg]."""
    sim = lift_chain(3, params)
    sim.world.rotate_to(0, math.pi / 2)
    t, y = _record(sim, 6.0, lambda: sim.world.joint_angle(0))
    return Measurement(math.degrees(max(y)), {"joint angle [deg]": (t, list(np.degrees(y)))})


def hold_after_lift(params=None) -> Measurement:
    """torqueHoldTest: one 90 degree double lift, then 10 s of holding; the largest sag [deg]."""
    sim, series, reached = _lift(2, params, hold=10.0)
    t, y = series
    held = [a for tt, a in zip(t, y) if tt >= 4.0]
    sag = 90.0 - min(held) if reached[0] else math.inf
    return Measurement(max(0.0, sag), {"joint angle [deg]": series}, "" if reached[0] else "the lift failed")


def hold_horizontal(params=None) -> Measurement:
    """A double lift to vertical, on down to horizontal on the other side, then 10 s of holding the
    two modules held out: the largest sag below horizontal [deg]."""
    sim, series, reached = _lift(2, params, hold=10.0, steps=2)
    t, y = series
    held = [a for tt, a in zip(t, y) if tt >= 8.0]
    sag = max(abs(a - 180.0) for a in held) if all(reached) else math.inf
    return Measurement(sag, {"joint angle [deg]": series}, "" if all(reached) else "a step failed")


def limited_stop(params=None) -> Measurement:
    """A joint-limited ATRON (the paper's gait-table modules) at the root of a chain rising at 45 degrees,
    driven into both stops (a target beyond one, then continuous rotation each way, about 2 N m of load
    at the stops): how far it ever gets past 90 degrees [deg]."""
    sim = _sim(
        robot_model(
            '<module name="root" type="ATRON limited" cell="0 0 0" pin="north"/>'
            '<module cell="1 0 1"/><module cell="2 0 2"/>',
            robot='offset="0 0 1" rest="none"',
            params=params,
        )
    )
    w = sim.world
    series_t, series_y = [], []
    for command in (
        lambda: w.rotate_to(0, math.radians(170)),
        lambda: w.rotate_continuous(0, -1.0),
        lambda: w.rotate_continuous(0, 1.0),
    ):
        command()
        t, y = _record(sim, 5.0, lambda: math.degrees(w.joint_angle(0)), every=1)
        series_t += t
        series_y += y
    return Measurement(max(0.0, max(abs(a) for a in series_y) - 90.0), {"joint angle [deg]": (series_t, series_y)})


def _gravity_torque(n_lifted: int, params=None) -> float:
    """Torque [N m] gravity exerts about the root's joint axis with n modules held out horizontally,
    from the simulated masses and poses (each lifted module's centre of mass is its centre; the
    root's south half has its centre of mass on the axis)."""
    sim = lift_chain(n_lifted, params)
    w = sim.world
    root = w.module_pose(0)
    axis = _rotate(np.asarray(root.rot), [0.0, 0.0, 1.0])  # the joint is the north half's z axis
    mass = w.total_mass() / w.num_modules()
    gravity = np.array([0.0, 0.0, -sim.model.world.gravity])
    torque = sum(
        np.cross(np.asarray(w.module_pose(m).pos) - np.asarray(root.pos), mass * gravity) @ axis
        for m in range(1, w.num_modules())
    )
    return float(abs(torque))


def double_lift_torque(params=None) -> Measurement:
    """Gravity torque of the double lift [N m], with the torque needed for 1-4 lifted modules."""
    needed = [_gravity_torque(n, params) for n in range(1, 5)]
    return Measurement(needed[1], {"gravity torque [N m]": ([1, 2, 3, 4], needed)})


def lift_capacity(params=None) -> Measurement:
    """The most modules held out horizontally that the root lifts by 90 degrees (0-4)."""
    n = 0
    for k in range(1, 5):
        _, _, reached = _lift(k, params)
        if not reached[0]:
            break
        n = k
    return Measurement(float(n))


def connection_survives_lift(params=None) -> Measurement:
    """The latches of a double lift neither open nor give: the largest change of the root-to-tip
    distance during four steps [m]."""
    sim = lift_chain(2, params)
    w = sim.world
    links = len(w.connections())
    d0 = np.linalg.norm(np.asarray(w.module_pose(2).pos) - np.asarray(w.module_pose(1).pos))
    worst = 0.0
    for k in range(1, 5):
        w.rotate_to(0, k * math.pi / 2, _core.Direction.positive)
        for _ in range(100):
            sim.step(4)
            d = np.linalg.norm(np.asarray(w.module_pose(2).pos) - np.asarray(w.module_pose(1).pos))
            worst = max(worst, abs(d - d0))
    if len(w.connections()) != links or w.stats().disconnects:
        return Measurement(math.inf, note="a latch opened")
    return Measurement(float(worst))


# ---- ATRON: body ---------------------------------------------------------------------------------


def atron_mass(params=None) -> Measurement:
    """One module's mass [kg]."""
    return Measurement(_sim(robot_model('<module cell="0 0 0"/>', params=params)).world.total_mass())


def atron_diameter(params=None) -> Measurement:
    """Twice the height of a module's centre resting on its equator on the ground [m]."""
    sim = _sim(robot_model('<module position="0 0 0.1" orientation="EW"/>', robot='rest="none"', params=params))
    sim.run(1.0)
    return Measurement(2 * float(sim.world.module_pose(0).pos[2]))


def neighbour_spacing(params=None) -> Measurement:
    """Distance between the centres of two latched lattice neighbours resting on the ground [m]."""
    sim = _sim(robot_model('<module cell="0 0 0"/><module cell="1 1 0"/>', params=params))
    sim.run(1.0)
    w = sim.world
    return Measurement(float(np.linalg.norm(np.asarray(w.module_pose(0).pos) - np.asarray(w.module_pose(1).pos))))


def atron_connectors(params=None) -> Measurement:
    """8 connectors, 4 male, 2 male and 2 female alternating on each hemisphere (1 = all true)."""
    w = _sim(robot_model('<module cell="0 0 0"/>', params=params)).world
    male = [w.is_male(0, c) for c in range(w.num_connectors(0))]
    ok = (
        len(male) == 8
        and sum(male) == 4
        and all(male[h * 4 + i] != male[h * 4 + (i + 1) % 4] for h in range(2) for i in range(4))
    )
    return Measurement(float(ok), note=f"{len(male)} connectors, {sum(male)} male")


def male_female_rule(params=None) -> Measurement:
    """Only a male connector initiates, only onto a female one, and male-male pairs are refused (1 = all hold)."""
    sim = _sim(
        robot_model(
            '<module name="a" cell="0 0 0"/><module name="b" cell="1 1 0"/>',
            robot='infer_connections="false"',
            params=params,
        )
    )
    w = sim.world
    # the facing pairs of a and b: one male on each side, each facing a female
    pairs = [
        (ca, cb)
        for ca in range(8)
        for cb in range(8)
        if np.linalg.norm(np.asarray(w.connector_position(0, ca)) - np.asarray(w.connector_position(1, cb))) < 1e-6
    ]
    female_refused = all(not w.connect(m, c) for m, c in ((0, ca) for ca, _ in pairs) if not w.is_male(m, c))
    female_refused &= all(not w.connect(1, cb) for _, cb in pairs if not w.is_male(1, cb))
    opposite = all(w.is_male(0, ca) != w.is_male(1, cb) for ca, cb in pairs)
    male = (
        next((m, c) for m, c in ((0, ca) for ca, _ in pairs) if w.is_male(m, c))
        if any(w.is_male(0, ca) for ca, _ in pairs)
        else next((1, cb) for _, cb in pairs if w.is_male(1, cb))
    )
    started = w.connect(*male)
    sim.run(3.1)
    latched = w.is_connected(*male)
    # an explicit connection of two male connectors is rejected by the description checks
    males = [c for c in range(8) if w.is_male(0, c)]
    model = robot_model(
        '<module name="a" cell="0 0 0"/><module name="b" cell="1 1 0"/>',
        robot='infer_connections="false"',
        params=params,
    )
    model.connections = [_core.ConnectionDef(0, males[0], 1, males[0])]
    try:
        _core.validate(model)
        male_male_refused = False
    except _core.DescriptionError:
        male_male_refused = True
    ok = bool(pairs) and female_refused and opposite and started and latched and male_male_refused
    return Measurement(float(ok), note=f"{len(pairs)} facing pairs")


def _connect_pair(params, gap: float = 0.0):
    """Two modules side by side on the ground, not latched; b moved `gap` [m] away from a. Returns
    (sim, male module, male connector)."""
    off = gap / math.sqrt(2)
    sim = _sim(
        robot_model(
            '<module name="a" cell="0 0 0"/><module name="b" cell="1 1 0"/>',
            robot='infer_connections="false" offset="0 0 0"',
            params=params,
        )
    )
    if gap:
        model = sim.model
        model.modules[1].pose = _core.Pose(
            np.asarray(model.modules[1].pose.pos) + [off, off, 0.0], model.modules[1].pose.rot
        )
        sim.close()
        sim = _sim(model)
    w = sim.world
    for ca in range(8):
        for cb in range(8):
            if (
                w.is_male(1, cb)
                and not w.is_male(0, ca)
                and np.linalg.norm(np.asarray(w.connector_position(0, ca)) - np.asarray(w.connector_position(1, cb)))
                < gap + 0.005
            ):
                return sim, 1, cb
    raise RuntimeError("no facing male-female pair")


def connect_time(params=None) -> Measurement:
    """From a male connect command to the latch closing [s]."""
    sim, m, c = _connect_pair(params)
    assert sim.world.connect(m, c)
    t0 = sim.time
    while not sim.world.is_connected(m, c) and sim.time - t0 < 10:
        sim.step(1)
    return Measurement(sim.time - t0 if sim.world.is_connected(m, c) else math.inf)


def disconnect_time(params=None) -> Measurement:
    """From a disconnect command to the latch opening [s]."""
    sim, m, c = _connect_pair(params)
    sim.world.connect(m, c)
    sim.run(3.1)
    assert sim.world.disconnect(m, c)
    t0 = sim.time
    while sim.world.is_connected(m, c) and sim.time - t0 < 10:
        sim.step(1)
    return Measurement(sim.time - t0 if not sim.world.is_connected(m, c) else math.inf)


def connect_capture(params=None) -> Measurement:
    """A connect with the partner module 1 cm away on the ground pulls it in and latches (1 = latched)."""
    sim, m, c = _connect_pair(params, gap=0.01)
    started = sim.world.connect(m, c)
    sim.run(3.1)
    return Measurement(float(started and sim.world.is_connected(m, c)))


# ---- ATRON: sensors and communication ------------------------------------------------------------


def _facing_pair(params, distance: float, tilt_deg: float = 0.0):
    """Two modules, gravity off, a male connector of b facing a female connector of a across `distance`
    [m], b's connector normal turned by tilt_deg about an axis across it. Returns (world, a conn, b conn)."""
    base = robot_model(
        '<module name="a" cell="0 0 0"/><module name="b" cell="1 1 0"/>',
        world='gravity="0"',
        robot='infer_connections="false" rest="none" offset="0 0 1"',
        params=params,
    )
    w = _core.World(base, 1)
    ca, cb = next(
        (ca, cb)
        for ca in range(8)
        for cb in range(8)
        if not w.is_male(0, ca)
        and w.is_male(1, cb)
        and np.linalg.norm(np.asarray(w.connector_position(0, ca)) - np.asarray(w.connector_position(1, cb))) < 1e-6
    )
    n = np.asarray(w.connector_normal(0, ca))
    p = np.asarray(w.connector_position(0, ca))
    axis = np.cross(n, [0.0, 0.0, 1.0])
    axis /= np.linalg.norm(axis)
    half = math.radians(tilt_deg) / 2
    r = np.array([math.cos(half), *(math.sin(half) * axis)])  # w, x, y, z
    pose = base.modules[1].pose
    centre = np.asarray(pose.pos) - p
    rotated = _rotate(r, centre) + p + distance * n
    base.modules[1].pose = _core.Pose(rotated, _qmul(r, np.asarray(pose.rot)))
    return _core.World(base, 1), ca, cb


def _qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def _rotate(q, v):
    qv = np.array([0.0, *v])
    conj = np.array([q[0], -q[1], -q[2], -q[3]])
    return _qmul(_qmul(q, qv), conj)[1:]


def _ir_heard(params, distance: float, tilt_deg: float = 0.0) -> bool:
    w, ca, cb = _facing_pair(params, distance, tilt_deg)
    comm = _core.Comm(w, 1)
    comm.send(1, cb, b"\x01\x02\x03")
    w.step(1)  # 3 bytes take 1.6 ms: heard at the first step boundary, before contacts move anything
    comm.advance()
    return any(p.channel == ca and p.sender == 1 for p in comm.take(0))


def _bisect(ok: Callable[[float], bool], lo: float, hi: float, tol: float) -> float:
    """The boundary between ok(lo) (true) and not ok(hi)."""
    if not ok(lo):
        return lo
    if ok(hi):
        return hi
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return 0.5 * (lo + hi)


def ir_range(params=None) -> Measurement:
    """The largest distance between facing connectors at which a packet is heard [m]."""
    return Measurement(_bisect(lambda d: _ir_heard(params, d), 0.002, 0.1, 2e-4))


def ir_cone(params=None) -> Measurement:
    """The full IR opening angle: twice the largest turn of the sender's normal still heard, 4 cm apart [deg]."""
    return Measurement(2 * _bisect(lambda a: _ir_heard(params, 0.04, a), 0.0, 40.0, 0.05))


def ir_throughput(params=None) -> Measurement:
    """Payload delivered per second over one IR channel kept full for 2 s [bytes/s]."""
    w, ca, cb = _facing_pair(params, 0.0)
    comm = _core.Comm(w, 1)
    got, t_first, t_last = 0, None, None
    packet = bytes(32)
    while w.time < 2.0:
        while comm.send(1, cb, packet):
            pass
        w.step(1)
        comm.advance()
        for p in comm.take(0):
            got += len(p.data)
            t_first = p.time if t_first is None else t_first
            t_last = p.time
    # bytes after the first packet, over the time they took
    return Measurement((got - len(packet)) / (t_last - t_first))


def ir_buffer(params=None) -> Measurement:
    """Bytes an idle channel's transmit queue accepts at once (one byte packets) [bytes]."""
    w, _, cb = _facing_pair(params, 0.0)
    comm = _core.Comm(w, 1)
    n = 0
    while n < 10000 and comm.send(1, cb, b"\x00"):
        n += 1
    return Measurement(float(n))


def _level_module(params):
    # a lone ATRON does not stand level on the ground (it rolls onto a dome), so the test bench holds it
    sim = _sim(
        robot_model('<module position="0 0 1" orientation="DU" pin="north"/>', robot='rest="none"', params=params)
    )
    sim.run(0.5)
    return [float(a) for a in sim.world.tilt(0)]


def tilt_level(params=None) -> Measurement:
    """A module held level (axis horizontal): the largest reading of its two horizontal axes [deg]."""
    tilt = _level_module(params)
    return Measurement(sorted(abs(a) for a in tilt)[1], note=f"readings {', '.join(f'{a:.2f}' for a in tilt)}")


def tilt_vertical(params=None) -> Measurement:
    """The same module: the reading of its vertical axis [deg] (magnitude)."""
    return Measurement(max(abs(a) for a in _level_module(params)))


def wheel_speed(params=None) -> Measurement:
    """The bundled two-wheeler with both wheels turning at full speed (the car controller's gait,
    through the Python API): mean speed of the centre of mass over 20 s after 2 s [m/s]."""
    from ..robots import load

    model = load("two-wheeler")
    if params is not None:
        ground = model.world.ground.name
        model.params = params  # the description sets no world field but the ground
        model.world.ground.name = ground
        model.world.ground.friction = params.get(f"material.{ground}.friction")
    sim = _sim(model)
    sim.module("wheel_left").rotate_continuous(1.0)
    sim.module("wheel_right").rotate_continuous(-1.0)
    sim.run(2.0)
    c0, t0 = sim.center_of_mass, sim.time
    t, y = _record(sim, 20.0, lambda: float(np.linalg.norm(sim.center_of_mass[:2] - c0[:2])), every=20)
    return Measurement(y[-1] / (sim.time - t0), {"distance [m]": (t, y)})


# ---- the paper's gaits (Christensen, Schultz, Stoy 2013) -------------------------------------------


def _gait_velocity(
    xml_name: str,
    actions: Dict[str, str],
    period: float,
    periods: int,
    params,
    seed: int = 1,
    without: Tuple[str, ...] = (),
) -> Measurement:
    """A bundled robot (less the modules named in `without`) whose modules run the bundled walker
    controller with fixed actions (the paper's HomeStop / LeftRotate / RightRotate, one per period),
    as real controller processes; the mean horizontal speed of the centre of mass over the periods
    after the first [m/s]."""
    from ..robots import find_description

    text = find_description(xml_name).read_text()
    for name in without:
        text = re.sub(rf'<module name="{name}"[^>]*/>', "", text)
    model = _core.parse_description(text, xml_name)
    _apply_world(model, params)
    for m in model.modules:
        m.controller = "walker"
        m.controller_args = f"action={actions.get(m.name, 'home')} period_ms={int(period * 1000)}"
    with Simulation(model, seed=seed) as sim:
        sim.run(period)
        c0, t0 = sim.center_of_mass, sim.time
        t, y = [0.0], [0.0]
        for _ in range(periods):
            sim.run(period)
            t.append(sim.time - t0)
            y.append(float(np.linalg.norm(sim.center_of_mass[:2] - c0[:2])))
        faults = len(sim.faults)
    return Measurement(y[-1] / t[-1], {"distance [m]": (t, y)}, f"{faults} controller faults" if faults else "")


#: the two-wheeler's best gait: both wheels turning, opposite joint directions (they face apart)
TWO_WHEELER_GAIT = {"wheel_left": "left", "wheel_right": "right"}
#: the quadruped's best gait of Sect. 6.1 (docs/REPRODUCTION.md: controller 1212): the body holds, the
#: legs turn, the two sides in opposite joint directions
QUADRUPED_GAIT = {"leg_fl": "left", "leg_fr": "right", "leg_bl": "left", "leg_br": "right"}


def paper_two_wheeler(params=None) -> Measurement:
    """The two-wheeler with its best fixed gait, T = 7 s, 5 periods [m/s]."""
    return _gait_velocity("two-wheeler", TWO_WHEELER_GAIT, 7.0, 5, params)


def paper_quadruped(params=None) -> Measurement:
    """The 8-module quadruped with its best fixed gait of Sect. 6.1, T = 7 s, 5 periods [m/s]."""
    return _gait_velocity("quadruped", QUADRUPED_GAIT, 7.0, 5, params)


#: the walker's action of each of the learner's action numbers (ACTION_NAMES: HomeStop, RightRotate, LeftRotate)
_WALKER = ("home", "right", "left")
_QUADRUPED_LEGS = ("leg_fl", "leg_fr", "leg_bl", "leg_br")
#: fixed quadruped controllers (Sect. 6.1 codes, one digit per leg fl fr bl br) checked against their
#: images under the robot's symmetries: the best gaits and their neighbours
MIRROR_CODES = ("1212", "1202", "0212", "1012", "0012", "1122", "1111", "1221")
MIRROR_SEEDS = 3


def quadruped_code_velocity(
    code: str, params=None, seed: int = 1, periods: int = 3, without: Tuple[str, ...] = ()
) -> float:
    """Mean speed of the quadruped with one fixed Sect. 6.1 controller (T = 7 s) [m/s]."""
    actions = {leg: _WALKER[int(ch)] for leg, ch in zip(_QUADRUPED_LEGS, code)}
    return _gait_velocity("quadruped", actions, 7.0, periods, params, seed=seed, without=without).value


def mirror_code(code: str) -> str:
    """The gait of the quadruped's mirror image through its front-back plane: front and back legs swap,
    and each turns the other way (1 <-> 2)."""
    flip = code.translate(str.maketrans("12", "21"))
    return flip[2:] + flip[:2]


def rotated_code(code: str) -> str:
    """The gait of the quadruped turned half a turn about the vertical: fl <-> br, fr <-> bl, each leg
    turning as before (a rotation keeps the sense of turning)."""
    return code[::-1]


def quadruped_mirror(params=None) -> Measurement:
    """Each controller of MIRROR_CODES against its images under the robot's symmetries (front-back
    mirror, half turn), MIRROR_SEEDS seeds each, on the quadruped without its head (the head module
    sits on one side of the top, so the paper's robot has neither symmetry; without it, it has both):
    the largest difference, relative to the faster, over the pairs that walk (the faster at least a
    tenth of the best) [-]. Turning every leg the other way (1212 -> 2121) is not a symmetry: it runs
    the gait backwards, and friction and gravity are not reversible."""
    speeds: Dict[str, float] = {}

    def speed(c: str) -> float:
        if c not in speeds:
            speeds[c] = float(
                np.mean(
                    [quadruped_code_velocity(c, params, seed=k, without=("head",)) for k in range(1, MIRROR_SEEDS + 1)]
                )
            )
        return speeds[c]

    pairs = [(c, img(c)) for c in MIRROR_CODES for img in (mirror_code, rotated_code) if img(c) != c]
    for a, b in pairs:
        speed(a), speed(b)
    best = max(speeds.values())
    worst, rows = 0.0, []
    for a, b in pairs:
        va, vb = speeds[a], speeds[b]
        if max(va, vb) >= 0.1 * best:
            worst = max(worst, abs(va - vb) / max(va, vb))
        rows.append(f"{a} {va * 100:.2f} / {b} {vb * 100:.2f}")
    return Measurement(worst, note="cm/s: " + "; ".join(rows))


def gait_convergence(params=None) -> Measurement:
    """The best fixed gait (1212) with the solver's effort doubled: twice the QuickStep iterations and
    every island on the direct solver; the largest relative change of its speed [-]."""
    base = quadruped_code_velocity("1212", params)
    model = _core.parse_description('<ussr version="1"><robot><module cell="0 0 0"/></robot></ussr>')
    _apply_world(model, params)
    w = model.world
    changes = []
    with world_settings(solver_iterations=2 * w.solver_iterations):
        changes.append(quadruped_code_velocity("1212", params))
    with world_settings(direct_max_rows=_core.DIRECT_ALWAYS):
        changes.append(quadruped_code_velocity("1212", params))
    rel = max(abs(v - base) / base for v in changes)
    return Measurement(
        rel, note=f"{base * 100:.2f} cm/s; doubled iterations {changes[0] * 100:.2f}, all direct {changes[1] * 100:.2f}"
    )


MILLIPEDE_LEGS = 16  # 40 modules, about 290 rows: above direct_max_rows, so QuickStep is what is checked


MILLIPEDE_PERIODS = 10  # 0.5 QuickStep iterations per row walked 3 periods well, then the hips fell behind and jammed


def millipede_velocity(
    params=None, mirror: bool = False, legs: int = MILLIPEDE_LEGS, periods: int = MILLIPEDE_PERIODS
) -> float:
    """The Sect. 6.8 millipede walking with its hips turning (left hips one way, right hips the
    other; `mirror`: all the other way), walker processes, T = 7 s: mean speed over `periods`
    periods after the first [m/s]."""
    from ..robots import load

    model = load("millipede", legs=legs)
    _apply_world(model, params)
    for m in model.modules:
        act = "home"
        if m.name.startswith("hip_"):
            act = "left" if m.name.endswith("_l") != mirror else "right"
        m.controller, m.controller_args = "walker", f"action={act} period_ms=7000"
    with Simulation(model, seed=1) as sim:
        sim.run(7.0)
        c0 = sim.center_of_mass
        sim.run(7.0 * periods)
        d = sim.center_of_mass[:2] - c0[:2]
    return math.sqrt(d[0] * d[0] + d[1] * d[1]) / (7.0 * periods)


def millipede_convergence(params=None) -> Measurement:
    """The 40-module millipede's gait with the solver's effort doubled (twice the QuickStep iterations,
    per row too), and its mirror image: the largest relative change of the speed [-]."""
    model = _core.parse_description('<ussr version="1"><robot><module cell="0 0 0"/></robot></ussr>')
    _apply_world(model, params)
    w = model.world
    base = millipede_velocity(params)
    with world_settings(solver_iterations=2 * w.solver_iterations, iterations_per_row=2 * w.iterations_per_row):
        doubled = millipede_velocity(params)
    mirrored = millipede_velocity(params, mirror=True)
    rel = max(abs(v - base) / base for v in (doubled, mirrored))
    return Measurement(
        rel, note=f"{base * 100:.2f} cm/s; effort doubled {doubled * 100:.2f}, mirrored {mirrored * 100:.2f}"
    )


def loaded_leg_turn(params=None) -> Measurement:
    """A quadruped leg on the ground (the body held at home, the other legs too) turning continuously:
    the time of its first full 360 degrees [s]."""
    from ..robots import load

    model = load("quadruped")
    _apply_world(model, params)
    sim = Simulation(model, seed=1, controllers=False)
    leg = sim.world.module_index("leg_fl")
    for m in range(sim.world.num_modules()):
        sim.world.stop(m)
    sim.run(1.0)
    sim.world.rotate_continuous(leg, 1.0)
    t0, turned, last = sim.time, 0.0, sim.world.joint_angle(leg)
    ts, ys = [0.0], [0.0]
    while abs(turned) < 2 * math.pi and sim.time - t0 < 20.0:
        sim.step(2)
        a = sim.world.joint_angle(leg)
        turned += math.remainder(a - last, 2 * math.pi)
        last = a
        ts.append(sim.time - t0)
        ys.append(math.degrees(abs(turned)))
    done = abs(turned) >= 2 * math.pi
    return Measurement(
        sim.time - t0 if done else math.inf,
        {"leg angle [deg]": (ts, ys)},
        "" if done else "the turn did not finish in 20 s",
    )


def paper_wheels_faster(params=None) -> Measurement:
    """Sect. 6.2, "wheeled locomotion is faster than legged locomotion": two-wheeler speed over
    quadruped speed with their best fixed gaits [-]."""
    return Measurement(paper_two_wheeler(params).value / max(paper_quadruped(params).value, 1e-9))


# ---- M-TRAN III ------------------------------------------------------------------------------------


def _mtran_free(params):
    return _sim(
        robot_model(
            '<module type="MTRAN" cell="0 0 0" orientation="+x+y"/>',
            world='gravity="0"',
            robot='rest="none"',
            params=params,
        )
    )


def mtran_joint_limit(params=None) -> Measurement:
    """A free module told to turn each joint to +-120 degrees: the largest angle reached [deg]."""
    sim = _mtran_free(params)
    w = sim.world
    series = {}
    peak = 0.0
    for j, target in ((0, 120.0), (1, -120.0)):
        w.rotate_to(0, math.radians(target), _core.Direction.shortest, j)
        t, y = _record(sim, 2.5, lambda j=j: w.joint_angle(0, j))
        series[f"joint {j} [deg]"] = (t, list(np.degrees(y)))
        peak = max(peak, max(abs(math.degrees(a)) for a in y))
    return Measurement(peak, series)


def mtran_joint_speed(params=None) -> Measurement:
    """A free module's joint turning continuously: its speed in the middle of the range [deg/s]."""
    sim = _mtran_free(params)
    w = sim.world
    w.rotate_to(0, math.radians(-90), _core.Direction.shortest, 0)
    sim.run(2.5)
    w.rotate_continuous(0, 1.0, 0)
    t, y = _record(sim, 2.5, lambda: w.joint_angle(0, 0), every=1)
    mid = [(tt, a) for tt, a in zip(t, y) if abs(a) < math.radians(45)]
    speed = (mid[-1][1] - mid[0][1]) / (mid[-1][0] - mid[0][0])
    return Measurement(math.degrees(speed), {"joint 0 [deg]": (t, list(np.degrees(y)))})


def mtran_lift_capacity(params=None) -> Measurement:
    """The most modules held out horizontally, end to end, that a moving joint lifts by 45 degrees
    (the root module pinned by its north block; joint 1 lifts its south block and the chain)."""

    def lifts(n: int) -> bool:
        mods = "".join(
            f'<module name="m{i}" type="MTRAN" cell="{2 * i} 0 0" orientation="+x+y"{_PIN if i == 0 else ""}/>'
            for i in range(n + 1)
        )
        sim = _sim(robot_model(mods, robot='offset="0 0 1" rest="none"', params=params))
        sim.world.rotate_to(0, math.radians(45), _core.Direction.shortest, 1)
        sim.run(3.0)
        return abs(math.degrees(sim.world.joint_angle(0, 1)) - 45) < 2

    n = 0
    for k in range(1, 9):
        if not lifts(k):
            break
        n = k
    return Measurement(float(n))


def mtran_mass(params=None) -> Measurement:
    """One module's mass [kg]."""
    return Measurement(_mtran_free(params).world.total_mass())


def mtran_envelope(params=None) -> Measurement:
    """Length of a straight module: between its two end-face connectors [m]."""
    w = _mtran_free(params).world
    ends = [
        c for c in range(w.num_connectors(0)) if abs(abs(float(np.asarray(w.connector_normal(0, c))[0])) - 1) < 1e-9
    ]
    return Measurement(
        float(
            np.linalg.norm(np.asarray(w.connector_position(0, ends[0])) - np.asarray(w.connector_position(0, ends[1])))
        )
    )


def mtran_block_size(params=None) -> Measurement:
    """Width of a block: between its two side-face connectors [m]."""
    w = _mtran_free(params).world
    return Measurement(
        float(np.linalg.norm(np.asarray(w.connector_position(0, 1)) - np.asarray(w.connector_position(0, 2))))
    )


def mtran_connectors(params=None) -> Measurement:
    """6 connectors, the 3 of the north block male, the 3 of the south block female (1 = all true)."""
    w = _mtran_free(params).world
    male = [w.is_male(0, c) for c in range(w.num_connectors(0))]
    return Measurement(float(male == [True] * 3 + [False] * 3), note=f"{len(male)} connectors, {sum(male)} male")


SCENARIOS: Dict[str, Callable[..., Measurement]] = {
    f.__name__: f
    for f in (
        free_rotation,
        step_90,
        double_lift,
        triple_lift,
        hold_after_lift,
        hold_horizontal,
        limited_stop,
        double_lift_torque,
        lift_capacity,
        paper_two_wheeler,
        paper_quadruped,
        paper_wheels_faster,
        quadruped_mirror,
        gait_convergence,
        loaded_leg_turn,
        millipede_convergence,
        connection_survives_lift,
        atron_mass,
        atron_diameter,
        neighbour_spacing,
        atron_connectors,
        male_female_rule,
        connect_time,
        disconnect_time,
        connect_capture,
        ir_range,
        ir_cone,
        ir_throughput,
        ir_buffer,
        tilt_level,
        tilt_vertical,
        wheel_speed,
        mtran_joint_limit,
        mtran_joint_speed,
        mtran_lift_capacity,
        mtran_mass,
        mtran_envelope,
        mtran_block_size,
        mtran_connectors,
    )
}
