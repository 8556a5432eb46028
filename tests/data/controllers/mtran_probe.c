/* SPDX-License-Identifier: MIT */
/* Test controller, compiled by ussr from source: the M-TRAN calls, logged, so the Python twin
 * mtran_probe.py can be checked against it on the wire. */
#include "ussr/mtran.h"
#include "ussr/ussr.h"

int main(void) {
  uint8_t i;
  if (ussr_init() != USSR_OK) return 2;
  ussr_log_int("prox0=", mtran_proximity(0));
  ussr_log_int("to=", mtran_rotate_to_deg(0, 45));
  ussr_log_int("to=", mtran_rotate_to_deg(1, -90));
  ussr_log_int("to=", mtran_rotate_to_deg(1, 91));
  ussr_log_int("to=", mtran_rotate_to_deg(2, 0));
  ussr_log_int("rad=", mtran_rotate_to_rad(0, 1.2345f));
  ussr_log_int("rad=", mtran_rotate_to_rad(0, 1.6f));
  ussr_log_int("home=", mtran_home(1));
  ussr_log_int("cont=", mtran_rotate_continuous(1, 0.37f));
  ussr_log_int("cont=", mtran_rotate_continuous(0, -1.01f));
  ussr_log_int("stop=", mtran_stop(0));
  ussr_log_int("con=", mtran_connect(2));
  ussr_log_int("con=", mtran_connect(3));
  ussr_log_int("dis=", mtran_disconnect(0));
  ussr_log_int("idle=", mtran_wait_idle(200));
  for (i = 0; i < 2; ++i) {
    ussr_log_int("angle=", mtran_angle_deg(i));
    ussr_log_int("rotating=", mtran_is_rotating(i));
  }
  ussr_log_int("tilt=", mtran_tilt_x() * 10000 + mtran_tilt_y() * 100 + mtran_tilt_z());
  for (i = 0; i < 6; ++i) {
    ussr_log_int("prox=", mtran_proximity(i));
    ussr_log_int("near=", mtran_is_nearby(i) * 4 + mtran_is_connected(i) * 2 + mtran_is_latch_busy(i));
  }
  for (;;) ussr_delay(100);
}
