# SPDX-License-Identifier: MIT
"""Test controller: the Python twin of mtran_probe.c, line for line."""
import ussr.controller as u
from ussr.controller import mtran as m

if u.init() != u.OK:
    raise SystemExit(2)
u.log_int("prox0=", m.proximity(0))
u.log_int("to=", m.rotate_to_deg(0, 45))
u.log_int("to=", m.rotate_to_deg(1, -90))
u.log_int("to=", m.rotate_to_deg(1, 91))
u.log_int("to=", m.rotate_to_deg(2, 0))
u.log_int("rad=", m.rotate_to_rad(0, 1.2345))
u.log_int("rad=", m.rotate_to_rad(0, 1.6))
u.log_int("home=", m.home(1))
u.log_int("cont=", m.rotate_continuous(1, 0.37))
u.log_int("cont=", m.rotate_continuous(0, -1.01))
u.log_int("stop=", m.stop(0))
u.log_int("con=", m.connect(2))
u.log_int("con=", m.connect(3))
u.log_int("dis=", m.disconnect(0))
u.log_int("idle=", m.wait_idle(200))
for i in range(2):
    u.log_int("angle=", m.angle_deg(i))
    u.log_int("rotating=", m.is_rotating(i))
u.log_int("tilt=", m.tilt_x() * 10000 + m.tilt_y() * 100 + m.tilt_z())
for i in range(6):
    u.log_int("prox=", m.proximity(i))
    u.log_int("near=", m.is_nearby(i) * 4 + m.is_connected(i) * 2 + m.is_latch_busy(i))
while True:
    u.delay(100)
