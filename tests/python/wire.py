# SPDX-License-Identifier: MIT
"""A minimal controller written in Python against the wire protocol, for fault-injection tests.

Its frames are encoded and decoded by the protocol's one codec (cpp/controllers/protocol, bound as
``ussr._core.protocol``), and so are the opcodes; ``frame`` builds raw bytes around any payload, so a
test can still send exactly the malformed, truncated or oversized bytes a broken controller would.
"""

from __future__ import annotations

import socket
import struct

from ussr._core import protocol as P

HELLO, WELCOME, REFUSE, TICK, PACKET = P.OP_HELLO, P.OP_WELCOME, P.OP_REFUSE, P.OP_TICK, P.OP_PACKET
SLEEP, ROTATE_TO, ROTATE_CONTINUOUS, STOP, CONNECT, DISCONNECT, SEND, LOG, SENSE, BYE = (
    P.OP_SLEEP,
    P.OP_ROTATE_TO,
    P.OP_ROTATE_CONTINUOUS,
    P.OP_STOP,
    P.OP_CONNECT,
    P.OP_DISCONNECT,
    P.OP_SEND,
    P.OP_LOG,
    P.OP_SENSE,
    P.OP_BYE,
)
VERSION = P.VERSION
ANY_MODULE = P.ANY_MODULE
RADIO = P.CHANNEL_RADIO


def frame(op: int, payload: bytes = b"") -> bytes:
    """Raw frame bytes around any payload, well-formed or not (the codec makes the well-formed ones)."""
    return struct.pack("<HB", len(payload) + 1, op) + payload


def decoded(result: tuple) -> dict:
    """The fields of a decoder's (status, fields), which must have decoded."""
    status, fields = result
    assert status == P.OK, P.status_text(status)
    return fields


def atron_block(
    angle: float,
    flags: int,
    connected: int,
    nearby: int,
    latch: int = 0,
    speed: float = 0.5,
    tilt=(3, -4, 5),
    proximity: bytes = b"",
) -> bytes:
    """An ATRON sensor block of a TICK."""
    return P.encode_atron_sensors(angle, speed, flags, connected, latch, nearby, list(tilt), proximity)


def mtran_block(
    angle, speed, flags: int, connected: int, latch: int, nearby: int, tilt, proximity: bytes = b""
) -> bytes:
    """An M-TRAN sensor block of a TICK (angle and speed: one value per joint)."""
    return P.encode_mtran_sensors(list(angle), list(speed), flags, connected, latch, nearby, list(tilt), proximity)


class WireController:
    """One controller connection; methods mirror the protocol's opcodes."""

    def __init__(
        self,
        endpoint: str,
        module: int = ANY_MODULE,
        version: int = VERSION,
        timeout: float = 10.0,
        token: bytes = b"wire-test",
    ):
        if endpoint.startswith("tcp:"):
            host, port = endpoint[4:].rsplit(":", 1)
            self.sock = socket.create_connection((host, int(port)), timeout=timeout)
        else:
            self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            self.sock.settimeout(timeout)
            try:
                self.sock.connect(endpoint[5:] if endpoint.startswith("unix:") else endpoint)
            except OSError:
                self.sock.close()
                raise
        self.family, self.connectors = P.FAMILY_ATRON, 8  # until WELCOME says
        self.raw(P.encode_hello(module, token, version))

    def raw(self, data: bytes) -> None:
        self.sock.sendall(data)

    def read_frame(self) -> tuple[int, bytes]:
        """Next frame as (opcode, payload); (-1, b"") at end of stream."""
        head = self._exact(2)
        if head is None:
            return -1, b""
        (length,) = struct.unpack("<H", head)
        body = self._exact(length)
        if body is None:
            return -1, b""
        return body[0], body[1:]

    def _exact(self, n: int):
        buf = b""
        while len(buf) < n:
            chunk = self.sock.recv(n - len(buf))
            if not chunk:
                return None
            buf += chunk
        return buf

    def welcome(self) -> dict:
        op, p = self.read_frame()
        if op == REFUSE:
            return {"refused": decoded(P.decode_refuse(p))["text"].decode()}
        assert op == WELCOME, op
        w = decoded(P.decode_welcome(p))
        self.family, self.connectors = w["family"], w["connectors"]
        return dict(
            version=w["version"],
            module=w["module"],
            count=w["module_count"],
            seed=w["seed"],
            time_ms=w["time"],
            family=w["family"],
            connectors=w["connectors"],
            joints=w["joints"],
            name=w["name"].decode(),
            args=w["args"].decode(),
        )

    def tick(self) -> dict:
        """Read a TICK and its packets; the sensor block decoded for the WELCOME's family (an M-TRAN's
        angle and speed are pairs, one value per joint)."""
        op, p = self.read_frame()
        if op != TICK:
            return {"op": op}
        t = decoded(P.decode_tick(p))
        if self.family == P.FAMILY_MTRAN:
            s = decoded(P.decode_mtran_sensors(t["sensors"], self.connectors))
            rotating = s["flags"] & (P.MTRAN_ROTATING_0 | P.MTRAN_ROTATING_1)
        else:
            s = decoded(P.decode_atron_sensors(t["sensors"], self.connectors))
            rotating = s["flags"] & P.ATRON_ROTATING
        packets = []
        for _ in range(t["packets"]):
            op2, q = self.read_frame()
            assert op2 == PACKET
            k = decoded(P.decode_packet(q))
            packets.append((k["channel"], k["data"]))
        return dict(
            op=TICK,
            time_ms=t["time"],
            angle=s["angle"],
            speed=s["speed"],
            flags=s["flags"],
            rotating=bool(rotating),
            connected=s["connected"],
            nearby=s["nearby"],
            moving=s["latch"],
            tilt=s["tilt"],
            packets=packets,
            proximity=s["proximity"],
            block=t["sensors"],
        )

    def sleep(self, wake_ms: int, flags: int = 0) -> None:
        self.raw(P.encode_sleep(wake_ms, flags))

    def rotate_to(self, angle: float, joint: int = 0, direction: int = 0) -> None:
        self.raw(P.encode_rotate_to(joint, angle, direction))

    def rotate_continuous(self, speed: float, joint: int = 0) -> None:
        self.raw(P.encode_rotate_continuous(joint, speed))

    def send(self, channel: int, data: bytes) -> None:
        self.raw(P.encode_send(channel, data))

    def log(self, text: str) -> None:
        self.raw(P.encode_log(text.encode()))

    def finish(self) -> int:
        """Sleep for good and wait for the simulator's BYE (or the end of the stream); returns its opcode."""
        self.sleep(0xFFFFFFFF)
        return self.read_frame()[0]

    def close(self) -> None:
        self.sock.close()
