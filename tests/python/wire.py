# SPDX-License-Identifier: MIT
"""A minimal controller written in Python against the wire protocol, for fault-injection tests.

It speaks the frames of cpp/controllers/protocol/protocol.h directly, so a test can send exactly
the malformed, truncated or oversized bytes a broken controller would.
"""

from __future__ import annotations

import socket
import struct

HELLO, WELCOME, REFUSE, TICK, PACKET = 0x01, 0x02, 0x03, 0x10, 0x11
SLEEP, ROTATE_TO, ROTATE_CONTINUOUS, STOP, CONNECT, DISCONNECT, SEND, LOG, SENSE, BYE = (
    0x20, 0x21, 0x22, 0x23, 0x24, 0x25, 0x26, 0x27, 0x28, 0x30)
VERSION = 2
ANY_MODULE = 0xFFFF
RADIO = 0xFF


def frame(op: int, payload: bytes = b"") -> bytes:
    return struct.pack("<HB", len(payload) + 1, op) + payload


class WireController:
    """One controller connection; methods mirror the protocol's opcodes."""

    def __init__(self, endpoint: str, module: int = ANY_MODULE, version: int = VERSION, timeout: float = 10.0,
                 token: bytes = b"wire-test"):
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
        self.raw(frame(HELLO, struct.pack("<HHB", version, module, len(token)) + token))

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
            return {"refused": p[1:1 + p[0]].decode()}
        assert op == WELCOME, op
        version, module, count, seed, time_ms, family, connectors, joints = struct.unpack_from("<HHHIIBBB", p)
        off = struct.calcsize("<HHHIIBBB")
        name = p[off + 1:off + 1 + p[off]].decode()
        off += 1 + p[off]
        args = p[off + 1:off + 1 + p[off]].decode()
        return dict(version=version, module=module, count=count, seed=seed, time_ms=time_ms, family=family,
                    connectors=connectors, joints=joints, name=name, args=args)

    def tick(self) -> dict:
        """Read a TICK and its packets."""
        op, p = self.read_frame()
        if op != TICK:
            return {"op": op}
        time_ms, npackets, nsensor = struct.unpack_from("<IBB", p)
        sensors = p[6:6 + nsensor]
        angle, speed, flags, connected, moving, nearby, tx, ty, tz = struct.unpack_from("<ffBBBBbbb", sensors)
        packets = []
        for _ in range(npackets):
            op2, q = self.read_frame()
            assert op2 == PACKET
            packets.append((q[0], q[2:2 + q[1]]))
        return dict(op=TICK, time_ms=time_ms, angle=angle, speed=speed, rotating=bool(flags & 1),
                    connected=connected, nearby=nearby, moving=moving, tilt=(tx, ty, tz), packets=packets,
                    proximity=sensors[15:])

    def sleep(self, wake_ms: int, flags: int = 0) -> None:
        self.raw(frame(SLEEP, struct.pack("<IB", wake_ms, flags)))

    def rotate_continuous(self, speed: float, joint: int = 0) -> None:
        self.raw(frame(ROTATE_CONTINUOUS, struct.pack("<Bf", joint, speed)))

    def send(self, channel: int, data: bytes) -> None:
        self.raw(frame(SEND, struct.pack("<BB", channel, len(data)) + data))

    def log(self, text: str) -> None:
        t = text.encode()
        self.raw(frame(LOG, bytes([len(t)]) + t))

    def finish(self) -> int:
        """Sleep for good and wait for the simulator's BYE (or the end of the stream); returns its opcode."""
        self.sleep(0xFFFFFFFF)
        return self.read_frame()[0]

    def close(self) -> None:
        self.sock.close()
