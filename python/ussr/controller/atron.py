# SPDX-License-Identifier: MIT
"""The ATRON controller API (atron.h / atron.c): the centre joint, the eight connectors (even = male), tilt
and proximity. Commands are queued and take effect at the next physics step; getters return the last tick's
values. Every command returns OK, E_ARG, E_FAMILY (not an ATRON) or E_CLOSED. Angles are computed in C float
arithmetic, so the wire carries the bits the C SDK sends."""

from __future__ import annotations

from . import session as _s
from .session import P
from .contacts import Contacts
from .session import S, f32

CONNECTORS = P.ATRON_CONNECTORS
ROTATING = P.ATRON_ROTATING

PI_F = f32(3.14159265)
TWO_PI_F = f32(6.28318531)
DEG_PER_RAD = f32(57.2957795)
RAD_PER_DEG = f32(0.0174532925)


class _State:
    def __init__(self) -> None:
        self.contacts = Contacts()
        self.reset()

    def reset(self) -> None:
        self.angle = 0.0
        self.speed = 0.0
        self.flags = 0
        self.contacts.reset()

    def parse(self, block: bytes) -> None:
        """The tick's sensor block (the session has checked its length)."""
        m = P.decode_atron_sensors(block, S.connectors)[1]
        self.angle, self.speed, self.flags = m["angle"], m["speed"], m["flags"]
        self.contacts.update(m)


_a = _State()
_s._families[_s.FAMILY_ATRON] = (_a, _a.parse)


def _ready() -> int:
    if not S.open:
        return _s.E_CLOSED
    return _s.OK if S.family == _s.FAMILY_ATRON else _s.E_FAMILY


def _sign(v: int) -> int:
    return 1 if v > 0 else -1 if v < 0 else 0


def _c_rem(a: int, b: int) -> int:
    """C's a % b (the sign of a)."""
    r = abs(a) % b
    return -r if a < 0 else r


# ---- centre joint: commands --------------------------------------------------------------------


def rotate_to_rad(rad: float, dir: int = 0) -> int:
    """Rotate to the absolute angle rad [rad, any finite value], direction dir (0 shortest, > 0 +, < 0 -)."""
    st = _ready()
    if st != _s.OK:
        return st
    rad = f32(rad)
    if not (-1e9 < rad < 1e9):  # also rejects NaN (1e9f is 1e9 exactly)
        return _s.E_ARG
    # wrap into (-pi, pi]
    turns = int(f32(rad / TWO_PI_F))
    rad = f32(rad - f32(f32(turns) * TWO_PI_F))
    if rad > PI_F:
        rad = f32(rad - TWO_PI_F)
    if rad <= -PI_F:
        rad = f32(rad + TWO_PI_F)
    return _s.out_motion(P.encode_rotate_to, 0, rad, _sign(dir))


def rotate_to_deg_dir(deg: int, dir: int) -> int:
    """Rotate to the absolute angle deg [degrees] in direction dir (0 shortest, > 0 +, < 0 -)."""
    d = _c_rem(int(deg), 360)
    if d < 0:
        d += 360
    if d > 180:
        d -= 360
    # 180 exactly as pi, so the product's rounding cannot wrap it to -pi
    return rotate_to_rad(PI_F if d == 180 else f32(d * RAD_PER_DEG), dir)


def rotate_to_deg(deg: int) -> int:
    """Rotate to the absolute angle deg [degrees, taken modulo 360] the shortest way."""
    return rotate_to_deg_dir(deg, 0)


def home() -> int:
    """Rotate to 0 degrees the shortest way."""
    return rotate_to_deg_dir(0, 0)


def rotate(dir: int) -> int:
    """Rotate to the next quadrant from the one nearest the current angle, in direction dir (0: E_ARG)."""
    st = _ready()
    if st != _s.OK:
        return st
    if not dir:
        return _s.E_ARG
    q = (quadrant() + (1 if dir > 0 else 3)) % 4
    return rotate_to_deg_dir(q * 90, dir)


def rotate_degrees(deg: int) -> int:
    """Rotate by deg degrees from the current angle, the way its sign says (|deg| < 360, else E_ARG)."""
    st = _ready()
    if st != _s.OK:
        return st
    deg = int(deg)
    if deg <= -360 or deg >= 360:
        return _s.E_ARG
    return rotate_to_rad(f32(_a.angle + f32(deg * RAD_PER_DEG)), _sign(deg))


def rotate_continuous(speed: float) -> int:
    """Rotate continuously at speed [fraction of the maximum, -1..1]; outside is E_ARG."""
    st = _ready()
    if st != _s.OK:
        return st
    speed = f32(speed)
    if not (-1.0 <= speed <= 1.0):
        return _s.E_ARG
    return _s.out_motion(P.encode_rotate_continuous, 0, speed)


def stop() -> int:
    """Stop the joint and hold it where it is."""
    st = _ready()
    if st != _s.OK:
        return st
    return _s.out_motion(P.encode_stop, 0)


def _latch(encode, c: int) -> int:
    st = _ready()
    if st != _s.OK:
        return st
    if not (0 <= c < S.connectors) or not is_male(c):
        return _s.E_ARG
    return _s.out_motion(encode, c)


def connect(c: int) -> int:
    """Start latching male connector c onto a nearby female one (takes seconds); E_ARG if c is odd or >= 8."""
    return _latch(P.encode_connect, c)


def disconnect(c: int) -> int:
    """Start unlatching male connector c (takes seconds); E_ARG if c is odd or >= 8."""
    return _latch(P.encode_disconnect, c)


# ---- centre joint: state (last tick) ----------------------------------------------------------


def angle_rad() -> float:
    """The joint angle [rad, (-pi, pi]]."""
    return _a.angle


def speed() -> float:
    """The joint speed [rad/s]."""
    return _a.speed


def is_rotating() -> bool:
    """Whether the joint is moving under a command."""
    return bool(_a.flags & ROTATING)


def angle_deg() -> int:
    """The joint angle [degrees, 0..359, rounded]."""
    d = f32(_a.angle * DEG_PER_RAD)
    if d < 0.0:
        d = f32(d + 360.0)
    r = int(f32(d + 0.5))
    return r - 360 if r >= 360 else 0 if r < 0 else r


def quadrant() -> int:
    """The quadrant nearest the joint angle: 0..3 for 0, 90, 180, 270 degrees."""
    return (angle_deg() + 45) // 90 % 4


def wait_idle(timeout: int = _s.FOREVER) -> int:
    """Sleep until the joint has stopped and no latch moves (at least one step after a motion command),
    running the message handler meanwhile: OK, WOKEN, E_TIMEOUT after timeout [ms] or E_BUSY."""
    st = _ready()
    if st != _s.OK:
        return st
    st = _s.turn_check()
    if st != _s.OK:
        return st
    timeout = _s._u32(timeout, "the timeout")
    deadline = _s.FOREVER if timeout == _s.FOREVER else _s.time_add(S.time, timeout)
    S.woken = False
    while True:
        if S.woken:
            return _s.take_woken()
        if not S.motion and not _a.flags & ROTATING and not _a.contacts.latch:
            return _s.OK
        if deadline != _s.FOREVER and S.time >= deadline:
            return _s.E_TIMEOUT
        _s.turn_end(deadline, _s.SLEEP_WAKE_ON_IDLE | _s.wake_flags())


# ---- connectors and sensors ------------------------------------------------------------------------


def is_male(c: int) -> bool:
    return 0 <= c < CONNECTORS and c % 2 == 0


def is_connected(c: int) -> bool:
    return _a.contacts.bit(_a.contacts.connected, c, CONNECTORS)


def is_latch_busy(c: int) -> bool:
    return _a.contacts.bit(_a.contacts.latch, c, CONNECTORS)


def is_nearby(c: int) -> bool:
    return _a.contacts.bit(_a.contacts.nearby | _a.contacts.connected, c, CONNECTORS)


def tilt_x() -> int:
    return _a.contacts.tilt[0]


def tilt_y() -> int:
    return _a.contacts.tilt[1]


def tilt_z() -> int:
    return _a.contacts.tilt[2]


def proximity(c: int) -> int:
    """The proximity reading of connector c [0 .. 255]; the first call turns the sensor on (0 until the
    next tick)."""
    return _a.contacts.read_proximity(c, CONNECTORS, _ready())
