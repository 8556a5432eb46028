/* SPDX-License-Identifier: MIT */
/* eight2car: USSR's classic ATRON self-reconfiguration, seven modules lying flat in a figure eight
 * (eight.xml) that turn themselves into a four-wheeled car (eight-car.xml) and drive away. Every
 * module runs this with the same script; a step counter passed on over IR sequences the 25 steps
 * (reconfig.h). The steps are those of USSR's token-passing EightToCar controller (its
 * CORRECT_CAR_WHEELS variant) with the token's bare hand-overs left out: module m (m0..m6, the
 * description's order) opens ('o') or closes ('c') the latch of a male connector, or turns its joint
 * a quarter ('r', +1 or -1).
 *
 * Arguments: drive=F  after the reconfiguration, rotate continuously at F (fraction of the top
 *                     speed, -1..1; the wheels) or hold (0, the default: the chassis)
 *            start_ms=N  when to start (default 1000)
 * Logs "eight2car: car" when the reconfiguration is done, "eight2car: failed" if a step failed. */
#include "ussr/atron.h"
#include "ussr/reconfig.h"
#include "ussr/ussr.h"

static const char SCRIPT[] =
    "0o0,3o4,3r-1,4r-1,4c6,1r-1,6o2,4r1,6r1,0c0,6o6,0r-1,1r1,0r1,5c4,2c4,1c4,4o6,3o6,1r1,3r1,1c6,3o0,3o2,1r1";

static UssrReconf reconf;

static void on_message(uint8_t channel, const uint8_t* data, uint8_t size) {
  (void)ussr_reconf_handle(&reconf, channel, data, size);
}

int main(void) {
  uint32_t start, wake;
  uint8_t status;
  float drive;
  ussr_set_message_handler(on_message);
  if (ussr_init() != USSR_OK) return 2;
  if (ussr_reconf_load(&reconf, SCRIPT) < 0) return 3;
  drive = ussr_arg_float("drive", 0.0f);
  start = (uint32_t)ussr_arg_int("start_ms", 1000);
  ussr_delay_until(start);
  ussr_reconf_start(&reconf);
  for (;;) {
    wake = USSR_FOREVER;
    status = ussr_reconf_poll(&reconf, &wake);
    if (status != USSR_RECONF_RUNNING) break;
    ussr_delay_until(wake);
  }
  ussr_log(status == USSR_RECONF_DONE ? "eight2car: car" : "eight2car: failed");
  if (status == USSR_RECONF_DONE && drive != 0.0f) atron_rotate_continuous(drive);
  for (;;) ussr_delay(USSR_FOREVER);
}
