# SPDX-License-Identifier: MIT
"""Test controller: the Python twin of probe.c, line for line."""
import struct

import ussr.controller as u


def bits(f: float) -> int:
    return struct.unpack("<I", struct.pack("<f", f))[0]


def log_hex(label: str, v: int) -> None:
    u.log(f"{label}{v:08x}")


if u.init() != u.OK:
    raise SystemExit(2)
u.log_int("id=", u.module_id())
u.log_int("count=", u.module_count())
u.log(u.module_name())
u.log_int("family=", u.family())
u.log_int("connectors=", u.connector_count())
u.log_int("joints=", u.joint_count())
u.log(u.args())
for _ in range(4):
    log_hex("u32=", u.random_u32())
for _ in range(3):
    log_hex("float=", bits(u.random_float()))
u.log_int("below7=", u.random_below(7))
u.log_int("below1e9=", u.random_below(1000000000))
u.log_int("i=", u.arg_int("i", -1))
u.log_int("big=", u.arg_int("big", -1))
log_hex("f=", bits(u.arg_float("f", 0.0)))
log_hex("g=", bits(u.arg_float("g", 0.0)))
log_hex("h=", bits(u.arg_float("h", 0.0)))
log_hex("bad=", bits(u.arg_float("bad", -2.0)))
fs = u.arg_floats("fs", 6)
u.log_int("fs=", len(fs))
for f in fs:
    log_hex("fs=", bits(f))
u.log_int("has flag=", u.arg_has("flag"))
u.log_int("has nope=", u.arg_has("nope"))
u.log_int("is mode=b=", u.arg_is("mode", "b"))
mode = u.arg_str("mode")
u.log_int("copy=", len(mode))
u.log(mode)
u.delay(35)  # not on the 10 ms grid of this scene's steps
u.log_int("t=", u.time_ms())
u.yield_()
u.log_int("t=", u.time_ms())
# the ATRON calls: commands with computed angles, refused arguments, sensors, SENSE
a = u.atron
u.log_int("prox0=", a.proximity(0))
u.log_int("to=", a.rotate_to_deg(-270))
u.log_int("rad=", a.rotate_to_rad(7.5, -1))
u.log_int("rad=", a.rotate_to_rad(-1e10, 0))
u.log_int("rot=", a.rotate(1))
u.log_int("rot=", a.rotate(0))
u.log_int("deg=", a.rotate_degrees(-135))
u.log_int("deg=", a.rotate_degrees(360))
u.log_int("cont=", a.rotate_continuous(1.5))
u.log_int("cont=", a.rotate_continuous(-0.3))
u.log_int("con=", a.connect(1))
u.log_int("con=", a.connect(0))
u.log_int("dis=", a.disconnect(2))
u.log_int("stop=", a.stop())
u.log_int("send=", u.send(9, b"x"))
u.log_int("send=", u.send(u.CHANNEL_RADIO, b"r"))
u.log_int("idle=", a.wait_idle(120))
u.log_int("angle=", a.angle_deg())
u.log_int("quadrant=", a.quadrant())
u.log_int("tilt=", a.tilt_x() * 10000 + a.tilt_y() * 100 + a.tilt_z())
for i in range(8):
    u.log_int("prox=", a.proximity(i))
    u.log_int("near=", a.is_nearby(i) * 4 + a.is_connected(i) * 2 + a.is_latch_busy(i))
while True:
    u.delay(u.FOREVER)
