# SPDX-License-Identifier: MIT
"""The connector part of every family's sensor block (sensors.c in the C SDK): masks, tilt and proximity."""

from __future__ import annotations

from . import session as _s


class Contacts:
    __slots__ = ("connected", "latch", "nearby", "tilt", "proximity", "sense")

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.connected = self.latch = self.nearby = self.sense = 0
        self.tilt = [0, 0, 0]
        self.proximity = [0] * _s.MAX_CONNECTORS

    def decode(self, c, length: int, base: int) -> None:
        n = _s.S.connectors
        self.connected, self.latch, self.nearby = c.u8(), c.u8(), c.u8()
        self.tilt = [c.i8(), c.i8(), c.i8()]
        for i in range(min(n, _s.MAX_CONNECTORS)):
            self.proximity[i] = c.u8() if length > base else 0
        # a connected partner counts as a receiver even if the simulator calls it not nearby
        _s.S.reach = self.nearby | self.connected
        _s.S.reach_known = True

    def bit(self, mask: int, c: int, count: int) -> bool:
        return bool(0 <= c < _s.S.connectors and c < count and (mask >> c) & 1)

    def read_proximity(self, c: int, count: int, ready: int) -> int:
        # turn the sensor on once; readings come with the next tick
        if not self.sense & _s.SENSE_PROXIMITY and ready == _s.OK:
            if _s.out(_s.OP_SENSE, bytes((self.sense | _s.SENSE_PROXIMITY,))) == _s.OK:
                self.sense |= _s.SENSE_PROXIMITY
        return self.proximity[c] if 0 <= c < _s.S.connectors and c < count and c < _s.MAX_CONNECTORS else 0
