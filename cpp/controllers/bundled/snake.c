/* SPDX-License-Identifier: MIT */
/* snake: a token passed down a chain of modules. Arguments: head=1 on the first module,
 * period_ms=N (default 1000). The head sends a token ('T', u16 sequence, u8 hop 0) every period
 * on each IR channel with a neighbour; every module that gets one logs it and forwards it with
 * hop + 1 on every other channel with a neighbour. Between tokens the modules sleep. */
#include "ussr/ussr.h"

#define TOKEN 'T'
#define TOKEN_BYTES 4

/* send the token on each IR channel with a neighbour except skip; returns the channel mask used */
static uint8_t spread(uint16_t seq, uint8_t hop, uint8_t skip) {
  uint8_t packet[TOKEN_BYTES], c, mask = 0;
  packet[0] = TOKEN;
  packet[1] = (uint8_t)(seq & 0xff);
  packet[2] = (uint8_t)(seq >> 8);
  packet[3] = hop;
  for (c = 0; c < ussr_connector_count() && c < 8; ++c)
    if (c != skip && ussr_send(c, packet, TOKEN_BYTES) == USSR_OK) mask = (uint8_t)(mask | 1u << c);
  return mask;
}

static void on_message(uint8_t channel, const uint8_t* data, uint8_t size) {
  char line[80];
  UssrText t = ussr_text(line, sizeof line);
  uint16_t seq;
  uint8_t hop;
  if (size != TOKEN_BYTES || data[0] != TOKEN || channel == USSR_CHANNEL_RADIO) return;
  seq = (uint16_t)(data[1] | data[2] << 8);
  hop = data[3];
  ussr_text_str(&t, "token seq=");
  ussr_text_int(&t, seq);
  ussr_text_str(&t, " hop=");
  ussr_text_int(&t, hop);
  ussr_text_str(&t, " channel=");
  ussr_text_int(&t, channel);
  ussr_text_str(&t, " t=");
  ussr_text_int(&t, (int32_t)ussr_time_ms());
  ussr_log(line);
  /* a chain has fewer hops than modules: anything longer is going round a loop */
  if ((uint16_t)hop + 1 < ussr_module_count()) spread(seq, (uint8_t)(hop + 1), channel);
}

int main(void) {
  uint32_t period;
  uint16_t seq = 0;
  ussr_set_message_handler(on_message);
  if (ussr_init() != USSR_OK) return 2;
  period = (uint32_t)ussr_arg_int("period_ms", 1000);
  if (period == 0) period = 1000;
  if (!ussr_arg_is("head", "1"))
    for (;;) ussr_delay(USSR_FOREVER);
  /* the head: a new token every period */
  for (;;) {
    uint32_t next = ussr_time_ms() + period;
    char line[48];
    UssrText t = ussr_text(line, sizeof line);
    uint8_t mask = spread(seq, 0, 0xff);
    ussr_text_str(&t, "head sent seq=");
    ussr_text_int(&t, seq);
    ussr_text_str(&t, " mask=0x");
    ussr_text_hex(&t, mask, 2);
    ussr_log(line);
    ++seq;
    ussr_delay_until(next);
  }
}
