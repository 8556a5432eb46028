/* SPDX-License-Identifier: MIT */
/* a user's controller, built the way Python builds one: cc -std=c99 user.c -I<sdk>/include
 * -L<sdk>/lib -lussr_controller_host (only compiled and linked by the test, never run) */
#include <ussr/atron.h>
#include <ussr/ussr.h>

static void on_message(uint8_t channel, const uint8_t* data, uint8_t size) {
  (void)data;
  ussr_log_int("message on channel ", channel + size);
}

int main(void) {
  ussr_set_message_handler(on_message);
  if (ussr_init() != USSR_OK) return 2;
  atron_rotate_continuous(ussr_arg_float("speed", 1.0f));
  for (;;) ussr_delay(1000);
}
