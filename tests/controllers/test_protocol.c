/* SPDX-License-Identifier: MIT */
/* Host tests of the wire protocol: exact little-endian bytes, round trips, bounds, framing. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "protocol.h"

static int failures = 0;
#define CHECK(cond) CHECK_INTO(failures, "CHECK", cond)

static void test_layout_is_little_endian(void) {
  uint8_t buf[16];
  UssrCursor c = ussr_cursor(buf, sizeof buf);
  ussr_put_u16(&c, 0x1234);
  ussr_put_u32(&c, 0xA1B2C3D4u);
  ussr_put_f32(&c, 1.0f);
  CHECK(c.status == USSR_OK && c.pos == 10);
  CHECK(buf[0] == 0x34 && buf[1] == 0x12);
  CHECK(buf[2] == 0xD4 && buf[3] == 0xC3 && buf[4] == 0xB2 && buf[5] == 0xA1);
  CHECK(buf[6] == 0x00 && buf[7] == 0x00 && buf[8] == 0x80 && buf[9] == 0x3F); /* 1.0f = 0x3F800000 */
}

static void test_round_trip(void) {
  uint8_t buf[32], out[3];
  const uint8_t msg[3] = {'A', 'b', 'e'};
  UssrCursor w = ussr_cursor(buf, sizeof buf), r;
  ussr_put_u8(&w, 200);
  ussr_put_i8(&w, -5);
  ussr_put_u16(&w, 65535);
  ussr_put_u32(&w, 4000000000u);
  ussr_put_f32(&w, -0.1234f);
  ussr_put_bytes(&w, msg, 3);
  CHECK(w.status == USSR_OK);
  r = ussr_cursor(buf, w.pos);
  CHECK(ussr_get_u8(&r) == 200);
  CHECK(ussr_get_i8(&r) == -5);
  CHECK(ussr_get_u16(&r) == 65535);
  CHECK(ussr_get_u32(&r) == 4000000000u);
  CHECK(ussr_get_f32(&r) == -0.1234f);
  ussr_get_bytes(&r, out, 3);
  CHECK(memcmp(out, msg, 3) == 0);
  CHECK(r.status == USSR_OK && r.pos == w.pos);
  /* reading past the end fails, returns 0 and sticks */
  CHECK(ussr_get_u8(&r) == 0 && r.status == USSR_E_SHORT);
  CHECK(ussr_get_u32(&r) == 0 && r.status == USSR_E_SHORT);
}

static void test_overflow_sticks(void) {
  uint8_t buf[3];
  UssrCursor c = ussr_cursor(buf, sizeof buf);
  ussr_put_u16(&c, 1);
  ussr_put_u16(&c, 2); /* does not fit */
  CHECK(c.status == USSR_E_SPACE && c.pos == 2);
  ussr_put_u8(&c, 3); /* would fit, but the error sticks */
  CHECK(c.pos == 2);
}

static void test_frames(void) {
  uint8_t buf[64];
  uint16_t start, len = 0;
  UssrCursor c = ussr_cursor(buf, sizeof buf);
  start = ussr_frame_begin(&c, USSR_OP_HELLO);
  ussr_put_u16(&c, USSR_PROTOCOL_VERSION);
  ussr_put_u16(&c, 7);
  CHECK(ussr_frame_end(&c, start) == USSR_OK);
  CHECK(c.pos == 7 && buf[0] == 5 && buf[1] == 0 && buf[2] == USSR_OP_HELLO);
  CHECK(ussr_frame_peek(buf, 1, &len) == USSR_E_SHORT);
  CHECK(ussr_frame_peek(buf, 6, &len) == USSR_E_SHORT);
  CHECK(ussr_frame_peek(buf, 7, &len) == USSR_OK && len == 5);
  buf[0] = 0, buf[1] = 0;
  CHECK(ussr_frame_peek(buf, 7, &len) == USSR_E_FRAME);
  buf[0] = 0xff, buf[1] = 0xff;
  CHECK(ussr_frame_peek(buf, 7, &len) == USSR_E_FRAME);
}

int main(void) {
  test_layout_is_little_endian();
  test_round_trip();
  test_overflow_sticks();
  test_frames();
  if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
  else printf("protocol: all checks passed\n");
  return failures ? 1 : 0;
}
