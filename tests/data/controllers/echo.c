/* SPDX-License-Identifier: MIT */
/* Test controller, compiled by ussr from source: logs every packet it receives (channel, size,
 * first byte, time) and its random seed draw; sends a radio reply "E" + first byte if asked. */
#include "ussr/ussr.h"

static void on_message(uint8_t channel, const uint8_t* data, uint8_t size) {
  char line[64];
  UssrText t = ussr_text(line, sizeof line);
  ussr_text_str(&t, "got channel=");
  ussr_text_int(&t, channel);
  ussr_text_str(&t, " size=");
  ussr_text_int(&t, size);
  ussr_text_str(&t, " first=");
  ussr_text_int(&t, data[0]);
  ussr_text_str(&t, " t=");
  ussr_text_int(&t, (int32_t)ussr_time_ms());
  ussr_log(line);
  if (ussr_arg_is("reply", "1") && data[0] != 'E') {
    uint8_t reply[2];
    reply[0] = 'E';
    reply[1] = data[0];
    ussr_send(USSR_CHANNEL_RADIO, reply, 2);
  }
}

int main(void) {
  ussr_set_message_handler(on_message);
  if (ussr_init() != USSR_OK) return 2;
  ussr_log_int("random=", (int32_t)(ussr_random_u32() & 0x7fffffff));
  for (;;) ussr_delay(USSR_FOREVER);
}
