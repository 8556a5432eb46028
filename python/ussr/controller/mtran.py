# SPDX-License-Identifier: MIT
"""The M-TRAN controller API (mtran.h / mtran.c): two joints (0 turns the north block, 1 the south block,
-90..90 degrees), six connectors (0..2 male), tilt and proximity. Commands are queued and take effect at the
next physics step; getters return the last tick's values. Every command returns OK, E_ARG, E_FAMILY or
E_CLOSED."""

from __future__ import annotations

from . import session as _s
from .session import P
from .contacts import Contacts
from .session import S, f32

CONNECTORS = P.MTRAN_CONNECTORS
JOINTS = P.MTRAN_JOINTS
LIMIT_DEG = 90
ROTATING_0, ROTATING_1 = P.MTRAN_ROTATING_0, P.MTRAN_ROTATING_1

HALF_PI_F = f32(1.57079633)
DEG_PER_RAD = f32(57.2957795)
RAD_PER_DEG = f32(0.0174532925)
_LIMIT = f32(HALF_PI_F * f32(1.000001))


class _State:
    def __init__(self) -> None:
        self.contacts = Contacts()
        self.reset()

    def reset(self) -> None:
        self.angle = [0.0, 0.0]
        self.speed = [0.0, 0.0]
        self.flags = 0
        self.contacts.reset()

    def parse(self, block: bytes) -> None:
        """The tick's sensor block (the session has checked its length)."""
        m = P.decode_mtran_sensors(block, S.connectors)[1]
        self.angle, self.speed, self.flags = list(m["angle"]), list(m["speed"]), m["flags"]
        self.contacts.update(m)


_m = _State()
_s._families[_s.FAMILY_MTRAN] = (_m, _m.parse)


def _ready() -> int:
    if not S.open:
        return _s.E_CLOSED
    return _s.OK if S.family == _s.FAMILY_MTRAN else _s.E_FAMILY


def rotate_to_rad(j: int, rad: float) -> int:
    """Rotate joint j to rad [rad, -pi/2..pi/2]."""
    st = _ready()
    if st != _s.OK:
        return st
    rad = f32(rad)
    if not 0 <= j < JOINTS or not (-_LIMIT <= rad <= _LIMIT):
        return _s.E_ARG
    return _s.out_motion(P.encode_rotate_to, j, rad, 0)


def rotate_to_deg(j: int, deg: int) -> int:
    """Rotate joint j to deg [degrees, -90..90]."""
    st = _ready()
    if st != _s.OK:
        return st
    deg = int(deg)
    if deg < -LIMIT_DEG or deg > LIMIT_DEG:
        return _s.E_ARG
    # the ends exactly, so the product's rounding cannot put them outside
    rad = HALF_PI_F if deg == LIMIT_DEG else -HALF_PI_F if deg == -LIMIT_DEG else f32(deg * RAD_PER_DEG)
    return rotate_to_rad(j, rad)


def home(j: int) -> int:
    return rotate_to_rad(j, 0.0)


def rotate_continuous(j: int, speed: float) -> int:
    """Turn joint j continuously at speed [fraction of the maximum, -1..1]."""
    st = _ready()
    if st != _s.OK:
        return st
    speed = f32(speed)
    if not 0 <= j < JOINTS or not (-1.0 <= speed <= 1.0):
        return _s.E_ARG
    return _s.out_motion(P.encode_rotate_continuous, j, speed)


def stop(j: int) -> int:
    st = _ready()
    if st != _s.OK:
        return st
    if not 0 <= j < JOINTS:
        return _s.E_ARG
    return _s.out_motion(P.encode_stop, j)


def _latch(encode, c: int) -> int:
    st = _ready()
    if st != _s.OK:
        return st
    if not (0 <= c < S.connectors) or not is_male(c):
        return _s.E_ARG
    return _s.out_motion(encode, c)


def connect(c: int) -> int:
    return _latch(P.encode_connect, c)


def disconnect(c: int) -> int:
    return _latch(P.encode_disconnect, c)


def angle_rad(j: int) -> float:
    return _m.angle[j] if 0 <= j < JOINTS else 0.0


def speed(j: int) -> float:
    return _m.speed[j] if 0 <= j < JOINTS else 0.0


def angle_deg(j: int) -> int:
    d = f32(angle_rad(j) * DEG_PER_RAD)
    return int(f32(d - 0.5)) if d < 0.0 else int(f32(d + 0.5))


def is_rotating(j: int) -> bool:
    if not 0 <= j < JOINTS:
        return False
    return bool(_m.flags & (ROTATING_0 if j == 0 else ROTATING_1))


def wait_idle(timeout: int = _s.FOREVER) -> int:
    """Sleep until both joints have stopped and no latch moves (at least one step after a motion command):
    OK, E_TIMEOUT or E_BUSY. (As in the C SDK, wake() does not end this wait.)"""
    st = _ready()
    if st != _s.OK:
        return st
    st = _s.turn_check()
    if st != _s.OK:
        return st
    timeout = _s._u32(timeout, "the timeout")
    deadline = _s.FOREVER if timeout == _s.FOREVER else _s.time_add(S.time, timeout)
    while True:
        if not S.motion and not _m.flags & (ROTATING_0 | ROTATING_1) and not _m.contacts.latch:
            return _s.OK
        if deadline != _s.FOREVER and S.time >= deadline:
            return _s.E_TIMEOUT
        _s.turn_end(deadline, _s.SLEEP_WAKE_ON_IDLE | _s.wake_flags())


def is_male(c: int) -> bool:
    return 0 <= c < CONNECTORS // 2


def is_connected(c: int) -> bool:
    return _m.contacts.bit(_m.contacts.connected, c, CONNECTORS)


def is_latch_busy(c: int) -> bool:
    return _m.contacts.bit(_m.contacts.latch, c, CONNECTORS)


def is_nearby(c: int) -> bool:
    return _m.contacts.bit(_m.contacts.nearby | _m.contacts.connected, c, CONNECTORS)


def tilt_x() -> int:
    return _m.contacts.tilt[0]


def tilt_y() -> int:
    return _m.contacts.tilt[1]


def tilt_z() -> int:
    return _m.contacts.tilt[2]


def proximity(c: int) -> int:
    return _m.contacts.read_proximity(c, CONNECTORS, _ready())
