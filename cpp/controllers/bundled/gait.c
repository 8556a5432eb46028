/* SPDX-License-Identifier: MIT */
/* gait: an M-TRAN module's two joints follow sine waves, a waypoint at a time (a CPG-like periodic
 * gait; the robots' own gaits are set in their descriptions). Arguments, per joint j = 0, 1:
 *   aJ=DEG  amplitude [degrees] (default 0: the joint holds oJ)
 *   oJ=DEG  offset [degrees] (default 0)
 *   pJ=F    phase, a fraction of the period (default 0)
 *   period_ms=N (default 3000), steps=N waypoints per period (default 8)
 * Joint j's waypoint k is oJ + aJ sin(2 pi (k / steps + pJ)), clamped to the joint's -90..90
 * degrees, commanded at k * period / steps; the joint moves there at its own top speed. */
#include <math.h>

#include "ussr/mtran.h"
#include "ussr/ussr.h"

#define TWO_PI 6.2831853f

static int16_t clamp90(float deg) {
  return (int16_t)(deg > 90.0f ? 90 : deg < -90.0f ? -90 : (deg < 0 ? deg - 0.5f : deg + 0.5f));
}

int main(void) {
  float amp[2], off[2], phase[2];
  uint32_t period, steps, k, start;
  uint8_t j;
  if (ussr_init() != USSR_OK) return 2;
  amp[0] = ussr_arg_float("a0", 0), amp[1] = ussr_arg_float("a1", 0);
  off[0] = ussr_arg_float("o0", 0), off[1] = ussr_arg_float("o1", 0);
  phase[0] = ussr_arg_float("p0", 0), phase[1] = ussr_arg_float("p1", 0);
  period = (uint32_t)ussr_arg_int("period_ms", 3000);
  steps = (uint32_t)ussr_arg_int("steps", 8);
  if (period == 0 || steps == 0 || steps > period) {
    ussr_log("gait: period_ms and steps must be positive, steps at most period_ms; holding");
    for (;;) ussr_delay(USSR_FOREVER);
  }
  start = ussr_time_ms();
  for (k = 0;; ++k) {
    for (j = 0; j < 2; ++j)
      mtran_rotate_to_deg(j, clamp90(off[j] + amp[j] * sinf(TWO_PI * ((float)(k % steps) / (float)steps + phase[j]))));
    ussr_delay_until(start + (uint32_t)((uint64_t)(k + 1) * period / steps));
  }
}
