/* SPDX-License-Identifier: MIT */
/* fil_probe: a controller for the firmware tests (tests/python/test_firmware.py). Logs "start";
 * keeps the CPU busy for 23 ms (on an AVR a cycle-exact delay loop at F_CPU; the host build does
 * not wait); logs "done"; then four times waits 250 ms and logs the time ("t=250", ...). Every
 * packet logs "packet". Arguments: exit=N returns N from main after the four waits; deep=1 first
 * recurses through about 7 KB of stack (more than an ATmega128 has). */
#include "ussr/ussr.h"

#ifdef __AVR__
#include <util/delay.h>
#endif

static void on_packet(uint8_t channel, const uint8_t* data, uint8_t size) {
  (void)channel, (void)data, (void)size;
  ussr_log("packet");
}

static uint8_t deep(uint8_t n) {
  volatile uint8_t pad[64];
  pad[0] = n;
  return n ? (uint8_t)(deep((uint8_t)(n - 1)) + pad[0]) : 0;
}

int main(void) {
  uint8_t k;
  if (ussr_init() != USSR_OK) return 2;
  ussr_set_message_handler(on_packet);
  if (ussr_arg_is("deep", "1")) ussr_log_int("deep=", deep(100));
  ussr_log("start");
#ifdef __AVR__
  _delay_ms(23);
#endif
  ussr_log("done");
  for (k = 0; k < 4; ++k) {
    ussr_delay(250);
    ussr_log_int("t=", (int32_t)ussr_time_ms());
  }
  if (ussr_arg_has("exit")) return (int)ussr_arg_int("exit", 0);
  for (;;) ussr_delay(USSR_FOREVER);
}
