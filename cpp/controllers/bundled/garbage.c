/* SPDX-License-Identifier: MIT */
/* garbage (a fault-handling test): after after_ms [ms] (default 0), writes a malformed frame in
 * place of its turn, then waits for the simulator to hang up. Argument mode=
 *   oversize   a length field of 0xFFFF followed by a few bytes (the default)
 *   truncated  a SEND frame whose length promises more bytes than ever come
 *   badop      a well-formed frame with an opcode nobody knows
 *   random     64 random bytes */
#include "../src/transport.h"
#include "ussr/ussr.h"

int main(void) {
  uint8_t bytes[64], n = 0, i;
  if (ussr_init() != USSR_OK) return 2;
  ussr_delay((uint32_t)ussr_arg_int("after_ms", 0));
  if (ussr_arg_is("mode", "truncated")) {
    /* 40 bytes promised: opcode, channel 0, size 37, then only 2 bytes of the packet */
    const uint8_t frame[] = {40, 0, USSR_OP_SEND, 0, 37, 'x', 'y'};
    for (n = 0; n < sizeof frame; ++n) bytes[n] = frame[n];
  } else if (ussr_arg_is("mode", "badop")) {
    const uint8_t frame[] = {2, 0, 0x7f, 0};
    for (n = 0; n < sizeof frame; ++n) bytes[n] = frame[n];
  } else if (ussr_arg_is("mode", "random")) {
    for (n = 0; n < sizeof bytes; ++n) bytes[n] = (uint8_t)ussr_random_u32();
  } else {
    bytes[n++] = 0xff, bytes[n++] = 0xff;
    for (i = 0; i < 8; ++i) bytes[n++] = 0xee;
  }
  ussr_transport_write(bytes, n);
  ussr_transport_flush();
  /* read until the simulator closes the link, which ends the program */
  for (;;) ussr_transport_read(bytes, 1);
}
