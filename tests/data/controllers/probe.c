/* SPDX-License-Identifier: MIT */
/* Test controller, compiled by ussr from source: logs its module facts, random draws and parsed
 * arguments (floats as their bits), so the Python twin probe.py can be checked against it. */
#include <string.h>

#include "ussr/atron.h"
#include "ussr/ussr.h"

static uint32_t bits(float f) {
  uint32_t u;
  memcpy(&u, &f, sizeof u);
  return u;
}

static void log_hex(const char* label, uint32_t v) {
  char line[64];
  UssrText t = ussr_text(line, sizeof line);
  ussr_text_str(&t, label);
  ussr_text_hex(&t, v, 8);
  ussr_log(line);
}

int main(void) {
  float fs[6];
  char name[16];
  uint8_t i, n;
  if (ussr_init() != USSR_OK) return 2;
  ussr_log_int("id=", ussr_module_id());
  ussr_log_int("count=", ussr_module_count());
  ussr_log(ussr_module_name());
  ussr_log_int("family=", ussr_family());
  ussr_log_int("connectors=", ussr_connector_count());
  ussr_log_int("joints=", ussr_joint_count());
  ussr_log(ussr_args());
  for (i = 0; i < 4; ++i) log_hex("u32=", ussr_random_u32());
  for (i = 0; i < 3; ++i) log_hex("float=", bits(ussr_random_float()));
  ussr_log_int("below7=", (int32_t)ussr_random_below(7));
  ussr_log_int("below1e9=", (int32_t)ussr_random_below(1000000000u));
  ussr_log_int("i=", ussr_arg_int("i", -1));
  ussr_log_int("big=", ussr_arg_int("big", -1));
  log_hex("f=", bits(ussr_arg_float("f", 0.0f)));
  log_hex("g=", bits(ussr_arg_float("g", 0.0f)));
  log_hex("h=", bits(ussr_arg_float("h", 0.0f)));
  log_hex("bad=", bits(ussr_arg_float("bad", -2.0f)));
  n = ussr_arg_floats("fs", fs, 6);
  ussr_log_int("fs=", n);
  for (i = 0; i < n; ++i) log_hex("fs=", bits(fs[i]));
  ussr_log_int("has flag=", ussr_arg_has("flag"));
  ussr_log_int("has nope=", ussr_arg_has("nope"));
  ussr_log_int("is mode=b=", ussr_arg_is("mode", "b"));
  ussr_log_int("copy=", ussr_arg_copy("mode", name, sizeof name));
  ussr_log(name);
  ussr_delay(35); /* not on the 10 ms grid of this scene's steps */
  ussr_log_int("t=", (int32_t)ussr_time_ms());
  ussr_yield();
  ussr_log_int("t=", (int32_t)ussr_time_ms());
  /* the ATRON calls: commands with computed angles, refused arguments, sensors, SENSE */
  ussr_log_int("prox0=", atron_proximity(0));
  ussr_log_int("to=", atron_rotate_to_deg(-270));
  ussr_log_int("rad=", atron_rotate_to_rad(7.5f, -1));
  ussr_log_int("rad=", atron_rotate_to_rad(-1e10f, 0));
  ussr_log_int("rot=", atron_rotate(1));
  ussr_log_int("rot=", atron_rotate(0));
  ussr_log_int("deg=", atron_rotate_degrees(-135));
  ussr_log_int("deg=", atron_rotate_degrees(360));
  ussr_log_int("cont=", atron_rotate_continuous(1.5f));
  ussr_log_int("cont=", atron_rotate_continuous(-0.3f));
  ussr_log_int("con=", atron_connect(1));
  ussr_log_int("con=", atron_connect(0));
  ussr_log_int("dis=", atron_disconnect(2));
  ussr_log_int("stop=", atron_stop());
  ussr_log_int("send=", ussr_send(9, (const uint8_t*)"x", 1));
  ussr_log_int("send=", ussr_send(USSR_CHANNEL_RADIO, (const uint8_t*)"r", 1));
  ussr_log_int("idle=", atron_wait_idle(120));
  ussr_log_int("angle=", atron_angle_deg());
  ussr_log_int("quadrant=", atron_quadrant());
  ussr_log_int("tilt=", atron_tilt_x() * 10000 + atron_tilt_y() * 100 + atron_tilt_z());
  for (i = 0; i < 8; ++i) {
    ussr_log_int("prox=", atron_proximity(i));
    ussr_log_int("near=", atron_is_nearby(i) * 4 + atron_is_connected(i) * 2 + atron_is_latch_busy(i));
  }
  for (;;) ussr_delay(USSR_FOREVER);
}
