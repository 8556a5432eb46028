/* SPDX-License-Identifier: MIT */
/* nudge: one module asks its neighbour over IR to turn, the neighbour turns and answers.
 * Arguments: leader=1 on the module that asks. The leader sends 'N' (u8: how many times so far) on
 * every connector with a neighbour every 2 s. A follower's message handler notes the request and
 * calls ussr_wake(), so the main loop, asleep in ussr_delay, returns at once (USSR_WOKEN), turns
 * the joint a quarter turn and answers 'A' on the channel the request came in on. */
#include <ussr/atron.h>
#include <ussr/ussr.h>

static volatile uint8_t asked = 0, from = 0, count = 0;

/* runs inside ussr_delay / atron_wait_idle, like an interrupt: note the packet, wake the loop */
static void on_message(uint8_t channel, const uint8_t* data, uint8_t size) {
  if (size == 2 && data[0] == 'N') {
    asked = 1, from = channel, count = data[1];
    ussr_wake();
  } else if (size == 2 && data[0] == 'A') {
    ussr_log_int("leader: answered on connector ", channel);
  }
}

int main(void) {
  ussr_set_message_handler(on_message); /* before init: also gets the first tick's packets */
  if (ussr_init() != USSR_OK) return 2;
  if (ussr_arg_is("leader", "1")) {
    uint8_t n = 0, packet[2], c;
    for (;;) {
      packet[0] = 'N', packet[1] = ++n;
      for (c = 0; c < ussr_connector_count(); ++c) ussr_send(c, packet, sizeof packet); /* no neighbour: refused */
      ussr_delay(2000);
    }
  }
  for (;;) {
    if (ussr_delay(USSR_FOREVER) != USSR_WOKEN || !asked) continue; /* sleep until the handler wakes us */
    asked = 0;
    ussr_log_int("follower: nudged, request ", count);
    atron_rotate_degrees(90);
    atron_wait_idle(USSR_FOREVER);
    {
      uint8_t answer[2] = {'A', count};
      ussr_send(from, answer, sizeof answer);
    }
    ussr_log_int("follower: turned to ", atron_angle_deg());
  }
}
