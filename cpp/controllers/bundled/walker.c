/* SPDX-License-Identifier: MIT */
/* walker: one leg of a quadruped with a fixed action, repeated every period.
 * Arguments: action=right|left|home (default home), period_ms=N (default 7000), home_deg=N (the
 * home angle [degrees], default the angle at start).
 *   right  one full turn clockwise (negative direction) from home back to home
 *   left   one full turn counter-clockwise (positive direction)
 *   home   hold at home
 * A full turn is two directed half turns, each awaited with the idle wake. A turn still going at
 * the end of the period is cut there (logged once): the next period starts on time from where
 * the joint is, so the legs keep the period's beat. */
#include "ussr/atron.h"
#include "ussr/ussr.h"

/* the time left until deadline [ms], 0 once it has passed */
static uint32_t left(uint32_t deadline) { return deadline > ussr_time_ms() ? deadline - ussr_time_ms() : 0; }

int main(void) {
  int8_t dir = 0, late = 0, s;
  int16_t home;
  uint32_t period, end;
  if (ussr_init() != USSR_OK) return 2;
  if (ussr_arg_is("action", "right"))
    dir = -1;
  else if (ussr_arg_is("action", "left"))
    dir = 1;
  else if (ussr_arg_has("action") && !ussr_arg_is("action", "home"))
    ussr_log("walker: unknown action, holding at home");
  period = (uint32_t)ussr_arg_int("period_ms", 7000);
  if (period == 0) period = 7000;
  home = (int16_t)ussr_arg_int("home_deg", atron_angle_deg());
  atron_rotate_to_deg(home);
  /* periods on a fixed grid from the start, so every leg keeps the same beat */
  end = ussr_time_ms();
  for (;;) {
    end += period;
    if (end <= ussr_time_ms()) end = ussr_time_ms() + period;
    if (dir) {
      /* out to the far side, then on round to home, both the same way */
      atron_rotate_to_deg_dir((int16_t)(home + 180), dir);
      s = atron_wait_idle(left(end));
      if (s == USSR_OK) {
        atron_rotate_to_deg_dir(home, dir);
        s = atron_wait_idle(left(end));
      }
      if (s == USSR_E_TIMEOUT && !late) {
        ussr_log("walker: a full turn takes longer than the period; starting the next one on time");
        late = 1;
      }
    }
    ussr_delay_until(end);
  }
}
