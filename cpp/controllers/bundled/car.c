/* SPDX-License-Identifier: MIT */
/* car: a wheel module spins its joint continuously; a module with speed=0 holds its joint.
 * Arguments: speed=F (fraction of the maximum speed, -1..1, default 1), start_ms=N (wait before
 * driving [ms], default 0), wake_ms=N (how long each sleep lasts [ms], default 1000; the benchmark
 * uses 10 for a controller that wakes often). */
#include "ussr/atron.h"
#include "ussr/ussr.h"

int main(void) {
  float speed;
  uint32_t wake;
  int32_t start_ms;
  if (ussr_init() != USSR_OK) return 2;
  speed = ussr_arg_float("speed", 1.0f);
  if (speed > 1.0f) speed = 1.0f;
  if (speed < -1.0f) speed = -1.0f;
  start_ms = ussr_arg_int("start_ms", 0);
  /* hold until the start (for ever if not a wheel), then spin */
  if (speed == 0.0f || start_ms > 0) atron_stop();
  if (start_ms > 0) ussr_delay((uint32_t)start_ms);
  if (speed != 0.0f) atron_rotate_continuous(speed);
  /* nothing more to decide: sleep, waking every wake_ms */
  wake = (uint32_t)ussr_arg_int("wake_ms", 1000);
  if (wake == 0) wake = 1;
  for (;;) ussr_delay(wake);
}
