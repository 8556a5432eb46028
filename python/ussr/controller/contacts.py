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

    def update(self, m: dict) -> None:
        """The connector part of a decoded sensor block (masks, tilt, proximity: zeros unless sensed)."""
        self.connected, self.latch, self.nearby = m["connected"], m["latch"], m["nearby"]
        self.tilt = list(m["tilt"])
        self.proximity = list(m["proximity"]) + [0] * (_s.MAX_CONNECTORS - len(m["proximity"]))

    def bit(self, mask: int, c: int, count: int) -> bool:
        return bool(0 <= c < _s.S.connectors and c < count and (mask >> c) & 1)

    def read_proximity(self, c: int, count: int, ready: int) -> int:
        # turn the sensor on once; readings come with the next tick
        if not self.sense & _s.SENSE_PROXIMITY and ready == _s.OK:
            if _s.out(_s.P.encode_sense, self.sense | _s.SENSE_PROXIMITY) == _s.OK:
                self.sense |= _s.SENSE_PROXIMITY
        return self.proximity[c] if 0 <= c < _s.S.connectors and c < count and c < _s.MAX_CONNECTORS else 0
