/* SPDX-License-Identifier: MIT */
/* Host tests of the wire protocol: exact little-endian bytes of every message, round trips, the
 * status of every kind of malformed payload, the opcode table, the sensor blocks, framing; and the
 * same checks over every row of protocol.h's tables, expanded from them (a new row is tested
 * without new test code). */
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

/* ---- the message codec ------------------------------------------------------------------- */

/* a frame as bytes: the expected wire form of each message, written out by hand from protocol.h */
typedef struct {
  const char* what;
  uint8_t bytes[64];
  uint16_t n;
} Golden;

/* encode m, compare with the golden bytes, then decode the payload and encode that again */
static void round_trip(const UssrMessage* m, const Golden* g) {
  uint8_t buf[USSR_MAX_FRAME + 2], again[USSR_MAX_FRAME + 2];
  UssrCursor c = ussr_cursor(buf, sizeof buf), d = ussr_cursor(again, sizeof again);
  UssrMessage back;
  uint16_t len = 0;
  memset(&back, 0xa5, sizeof back);
  CHECK(ussr_encode_message(&c, m) == USSR_OK);
  if (c.pos != g->n || memcmp(buf, g->bytes, g->n) != 0) {
    fprintf(stderr, "%s: encoded bytes differ from protocol.h's layout\n", g->what);
    ++failures;
    return;
  }
  CHECK(ussr_frame_peek(buf, c.pos, &len) == USSR_OK && len + 2u == c.pos);
  CHECK(ussr_decode_message(buf + 2, len, &back) == USSR_OK && back.op == m->op);
  CHECK(ussr_encode_message(&d, &back) == USSR_OK && d.pos == c.pos && memcmp(again, buf, c.pos) == 0);
}

static const uint8_t token[3] = {'t', 'o', 'k'};
static const uint8_t abc[3] = {'a', 'b', 'c'};
static const uint8_t block[15] = {0, 0, 0x80, 0x3f, 0, 0, 0, 0xbf, 1, 0x03, 0, 0x07, 0xfd, 4, 90};

/* every message: its exact bytes (little-endian, [u16 length][u8 opcode][payload]) and a round trip */
static void test_every_message_has_the_documented_bytes(void) {
  UssrMessage m;
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_HELLO, m.u.hello.version = 2, m.u.hello.module = 0x0103, m.u.hello.token_size = 3;
  m.u.hello.token = token;
  {
    const Golden g = {"HELLO", {9, 0, 0x01, 2, 0, 3, 1, 3, 't', 'o', 'k'}, 11};
    round_trip(&m, &g);
  }
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_WELCOME;
  {
    UssrWelcome* w = &m.u.welcome;
    const Golden g = {
        "WELCOME",
        {25, 0, 0x02, 2, 0, 5, 0, 9, 0, 0x44, 0x33, 0x22, 0x11, 0xe8, 3, 0, 0, 1, 8, 1, 2, 'm', '5', 3, 'a', 'b', 'c'},
        27};
    w->version = 2, w->module = 5, w->module_count = 9, w->seed = 0x11223344u, w->time = 1000;
    w->family = USSR_FAMILY_ATRON, w->connectors = 8, w->joints = 1;
    w->name_size = 2, w->name = (const uint8_t*)"m5", w->args_size = 3, w->args = abc;
    round_trip(&m, &g);
  }
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_REFUSE, m.u.text.size = 3, m.u.text.text = abc;
  {
    const Golden g = {"REFUSE", {5, 0, 0x03, 3, 'a', 'b', 'c'}, 7};
    round_trip(&m, &g);
  }
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_TICK, m.u.tick.time = 0x01020304u, m.u.tick.packets = 2, m.u.tick.sensor_size = 15;
  m.u.tick.sensors = block;
  {
    const Golden g = {
        "TICK", {22, 0, 0x10, 4, 3, 2, 1, 2, 15, 0, 0, 0x80, 0x3f, 0, 0, 0, 0xbf, 1, 0x03, 0, 0x07, 0xfd, 4, 90}, 24};
    round_trip(&m, &g);
  }
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_PACKET, m.u.packet.channel = USSR_CHANNEL_RADIO, m.u.packet.size = 3, m.u.packet.data = abc;
  {
    const Golden g = {"PACKET", {6, 0, 0x11, 0xff, 3, 'a', 'b', 'c'}, 8};
    round_trip(&m, &g);
  }
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_SLEEP, m.u.sleep.wake = 0xffffffffu, m.u.sleep.flags = USSR_SLEEP_WAKE_ON_IDLE;
  {
    const Golden g = {"SLEEP", {6, 0, 0x20, 0xff, 0xff, 0xff, 0xff, 2}, 8};
    round_trip(&m, &g);
  }
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_ROTATE_TO, m.u.rotate_to.joint = 1, m.u.rotate_to.angle = -2.0f, m.u.rotate_to.dir = -1;
  {
    const Golden g = {"ROTATE_TO", {7, 0, 0x21, 1, 0, 0, 0, 0xc0, 0xff}, 9};
    round_trip(&m, &g);
  }
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_ROTATE_CONTINUOUS, m.u.rotate_continuous.joint = 0, m.u.rotate_continuous.speed = 0.5f;
  {
    const Golden g = {"ROTATE_CONTINUOUS", {6, 0, 0x22, 0, 0, 0, 0, 0x3f}, 8};
    round_trip(&m, &g);
  }
  {
    const uint8_t ops[4] = {USSR_OP_STOP, USSR_OP_CONNECT, USSR_OP_DISCONNECT, USSR_OP_SENSE};
    int i;
    for (i = 0; i < 4; ++i) {
      Golden g = {"STOP/CONNECT/DISCONNECT/SENSE", {2, 0, 0, 6}, 4};
      g.bytes[2] = ops[i];
      memset(&m, 0, sizeof m);
      m.op = ops[i], m.u.value = 6;
      round_trip(&m, &g);
    }
  }
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_SEND, m.u.packet.channel = 4, m.u.packet.size = 3, m.u.packet.data = abc;
  {
    const Golden g = {"SEND", {6, 0, 0x26, 4, 3, 'a', 'b', 'c'}, 8};
    round_trip(&m, &g);
  }
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_LOG, m.u.text.size = 0, m.u.text.text = abc;
  {
    const Golden g = {"LOG", {2, 0, 0x27, 0}, 4};
    round_trip(&m, &g);
  }
  memset(&m, 0, sizeof m);
  m.op = USSR_OP_BYE;
  {
    const Golden g = {"BYE", {1, 0, 0x30}, 3};
    round_trip(&m, &g);
  }
}

/* every proper prefix of a valid payload is USSR_E_SHORT (or, for the versioned ones, short before
 * the version), and one byte more is USSR_E_LONG: no truncated or padded frame decodes */
static void test_truncated_and_padded_payloads_are_errors(void) {
  const uint8_t* frames[] = {
      (const uint8_t*)"\x01\x02\x00\x03\x01\x03tok",
      (const uint8_t*)"\x02\x02\x00\x05\x00\x09\x00\x44\x33\x22\x11\xe8\x03\x00\x00\x01\x08\x01\x02m5\x03" "abc",
      (const uint8_t*)"\x03\x03" "abc",
      (const uint8_t*)"\x10\x04\x03\x02\x01\x02\x03" "abc",
      (const uint8_t*)"\x11\xff\x03" "abc",
      (const uint8_t*)"\x20\xff\xff\xff\xff\x02",
      (const uint8_t*)"\x21\x01\x00\x00\x00\xc0\xff",
      (const uint8_t*)"\x22\x00\x00\x00\x00\x3f",
      (const uint8_t*)"\x23\x06",
      (const uint8_t*)"\x26\x04\x03" "abc",
      (const uint8_t*)"\x27\x03" "abc",
  };
  const uint16_t sizes[] = {9, 25, 5, 10, 6, 6, 7, 6, 2, 6, 5};
  size_t i;
  for (i = 0; i < sizeof sizes / sizeof sizes[0]; ++i) {
    uint8_t buf[64];
    UssrMessage m;
    uint16_t n;
    memcpy(buf, frames[i], sizes[i]);
    CHECK(ussr_decode_message(buf, sizes[i], &m) == USSR_OK);
    for (n = 1; n < sizes[i]; ++n) {
      int8_t s = ussr_decode_message(buf, n, &m);
      if (s != USSR_E_SHORT) fprintf(stderr, "opcode 0x%02x cut to %u bytes: status %d\n", buf[0], n, s), ++failures;
    }
    buf[sizes[i]] = 0;
    CHECK(ussr_decode_message(buf, (uint16_t)(sizes[i] + 1), &m) == USSR_E_LONG);
  }
  /* BYE has no payload at all */
  {
    UssrMessage m;
    const uint8_t bye[2] = {USSR_OP_BYE, 0};
    CHECK(ussr_decode_message(bye, 1, &m) == USSR_OK && m.op == USSR_OP_BYE);
    CHECK(ussr_decode_message(bye, 2, &m) == USSR_E_LONG);
    CHECK(ussr_decode_bye(bye, 1) == USSR_E_LONG);
  }
}

static void test_bad_fields_have_their_own_status(void) {
  UssrMessage m;
  uint8_t buf[300];
  /* unknown opcodes, an empty frame */
  buf[0] = 0x7f;
  CHECK(ussr_decode_message(buf, 1, &m) == USSR_E_OPCODE);
  CHECK(ussr_decode_message(buf, 0, &m) == USSR_E_FRAME);
  /* another protocol version: only the version is read, whatever follows */
  {
    const uint8_t hello[3] = {USSR_OP_HELLO, 3, 0};
    const uint8_t welcome[2] = {USSR_OP_WELCOME, 9};
    CHECK(ussr_decode_message(hello, 3, &m) == USSR_E_OTHER_VERSION && m.u.hello.version == 3);
    CHECK(ussr_decode_message(welcome, 2, &m) == USSR_E_SHORT);
  }
  /* length fields above their limits, checked before the bytes they count */
  {
    const uint8_t token33[6] = {USSR_OP_HELLO, 2, 0, 0, 0, 33};
    const uint8_t packet129[3] = {USSR_OP_PACKET, 0, 129};
    const uint8_t send0[3] = {USSR_OP_SEND, 0, 0};
    const uint8_t send129[3] = {USSR_OP_SEND, 0, 129};
    CHECK(ussr_decode_message(token33, 6, &m) == USSR_E_LIMIT && m.u.hello.token_size == 33);
    CHECK(ussr_decode_message(packet129, 3, &m) == USSR_E_LIMIT && m.u.packet.size == 129);
    CHECK(ussr_decode_message(send0, 3, &m) == USSR_E_LIMIT);
    CHECK(ussr_decode_message(send129, 3, &m) == USSR_E_LIMIT);
  }
  /* WELCOME: a name or argument string over its limit, more connectors than the family has */
  {
    uint8_t w[24] = {USSR_OP_WELCOME, 2, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, USSR_FAMILY_MTRAN, 6, 2, 0, 0};
    CHECK(ussr_decode_message(w, 20, &m) == USSR_OK && m.u.welcome.connectors == 6);
    w[16] = 7;
    CHECK(ussr_decode_message(w, 20, &m) == USSR_E_LIMIT);
    w[15] = 9, w[16] = 8; /* a family this codec does not know: at most USSR_MAX_CONNECTORS */
    CHECK(ussr_decode_message(w, 20, &m) == USSR_OK);
    w[16] = 9;
    CHECK(ussr_decode_message(w, 20, &m) == USSR_E_LIMIT);
    w[16] = 0, w[18] = 32;
    CHECK(ussr_decode_message(w, 20, &m) == USSR_E_LIMIT && m.u.welcome.name_size == 32);
    w[18] = 0, w[19] = 128;
    CHECK(ussr_decode_message(w, 20, &m) == USSR_E_LIMIT && m.u.welcome.args_size == 128);
  }
  /* the encoders write nothing malformed */
  {
    UssrCursor c = ussr_cursor(buf, sizeof buf);
    UssrPacket p;
    UssrHello h;
    UssrWelcome w;
    UssrString t;
    static const uint8_t text[200];
    p.channel = 0, p.size = 0, p.data = buf;
    CHECK(ussr_encode_send(&c, &p) == USSR_E_LIMIT);
    c = ussr_cursor(buf, sizeof buf);
    p.size = 129;
    CHECK(ussr_encode_packet(&c, &p) == USSR_E_LIMIT);
    c = ussr_cursor(buf, sizeof buf);
    h.version = 2, h.module = 0, h.token_size = 33, h.token = buf;
    CHECK(ussr_encode_hello(&c, &h) == USSR_E_LIMIT);
    memset(&w, 0, sizeof w);
    w.family = USSR_FAMILY_ATRON, w.connectors = 9;
    c = ussr_cursor(buf, sizeof buf);
    CHECK(ussr_encode_welcome(&c, &w) == USSR_E_LIMIT);
    /* a LOG that does not fit a frame (its text apart from the output: memcpy must not overlap) */
    t.size = 200, t.text = text;
    c = ussr_cursor(buf + 210, 90);
    CHECK(ussr_encode_log(&c, &t) == USSR_E_SPACE);
    c = ussr_cursor(buf, sizeof buf);
    CHECK(ussr_encode_log(&c, &t) == USSR_E_FRAME);
  }
}

static void test_the_opcode_table_matches_the_codec(void) {
  const UssrOpcodeInfo* e;
  uint8_t i;
  int count = 0;
  for (i = 0; (e = ussr_opcode_at(i)) != 0; ++i, ++count) {
    /* a message of all zeros has exactly the table's fixed payload */
    UssrMessage m;
    uint8_t buf[USSR_MAX_FRAME + 2];
    UssrCursor c = ussr_cursor(buf, sizeof buf);
    memset(&m, 0, sizeof m);
    m.op = e->op;
    if (e->op == USSR_OP_SEND) m.u.packet.size = 1, m.u.packet.data = buf; /* SEND carries at least a byte */
    if (e->op == USSR_OP_HELLO || e->op == USSR_OP_WELCOME) m.u.hello.version = USSR_PROTOCOL_VERSION;
    CHECK(ussr_encode_message(&c, &m) == USSR_OK);
    CHECK(c.pos == 3u + e->payload + (e->op == USSR_OP_SEND));
    CHECK(ussr_opcode_info(e->op) == e && e->name && e->direction);
  }
  CHECK(count == 15); /* the protocol's 15 messages (a new one: the generic tests below cover it) */
  CHECK(ussr_opcode_info(0x7f) == 0 && ussr_opcode_info(0) == 0);
  CHECK(strcmp(ussr_opcode_info(USSR_OP_ROTATE_CONTINUOUS)->name, "ROTATE_CONTINUOUS") == 0);
  CHECK(ussr_opcode_info(USSR_OP_TICK)->direction == USSR_TO_CONTROLLER);
  CHECK(ussr_opcode_info(USSR_OP_BYE)->direction == (USSR_TO_CONTROLLER | USSR_TO_SIMULATOR));
  CHECK(strcmp(ussr_status_text(USSR_E_LONG), "bytes are left after the last field") == 0);
  CHECK(strcmp(ussr_status_text(99), "unknown status") == 0);
}

/* ---- sensor blocks ------------------------------------------------------------------------ */

static void test_sensor_blocks(void) {
  uint8_t buf[USSR_MAX_SENSOR_BYTES + 4];
  UssrCursor c = ussr_cursor(buf, sizeof buf);
  UssrAtronSensors a, a2;
  UssrMtranSensors m, m2;
  UssrConnectorSensors k;
  memset(&a, 0, sizeof a);
  a.angle = 1.0f, a.speed = -0.5f, a.flags = USSR_ATRON_ROTATING;
  a.connectors.connected = 0x03, a.connectors.latch = 0, a.connectors.nearby = 0x07;
  a.connectors.tilt[0] = -3, a.connectors.tilt[1] = 4, a.connectors.tilt[2] = 90;
  /* without proximity: the 15 bytes of the TICK test above */
  CHECK(ussr_encode_atron_sensors(&c, &a) == USSR_OK && c.pos == USSR_ATRON_SENSOR_BYTES);
  CHECK(memcmp(buf, block, sizeof block) == 0);
  memset(&a2, 0xee, sizeof a2);
  CHECK(ussr_decode_atron_sensors(buf, 15, 8, &a2) == USSR_OK);
  CHECK(a2.angle == 1.0f && a2.speed == -0.5f && a2.flags == 1 && a2.connectors.tilt[2] == 90);
  CHECK(a2.connectors.proximity_count == 0 && a2.connectors.proximity[7] == 0);
  /* with proximity: one byte per connector after the connector part */
  a.connectors.proximity_count = 8, a.connectors.proximity[0] = 200, a.connectors.proximity[7] = 9;
  c = ussr_cursor(buf, sizeof buf);
  CHECK(ussr_encode_atron_sensors(&c, &a) == USSR_OK && c.pos == 23 && buf[15] == 200 && buf[22] == 9);
  CHECK(ussr_decode_atron_sensors(buf, 23, 8, &a2) == USSR_OK && a2.connectors.proximity_count == 8);
  CHECK(a2.connectors.proximity[0] == 200 && a2.connectors.proximity[7] == 9);
  /* the length must be the base, or the base and one byte per connector */
  CHECK(ussr_decode_atron_sensors(buf, 14, 8, &a2) == USSR_E_SHORT);
  CHECK(ussr_decode_atron_sensors(buf, 16, 8, &a2) == USSR_E_SHORT);
  CHECK(ussr_decode_atron_sensors(buf, 24, 8, &a2) == USSR_E_LONG);
  CHECK(ussr_decode_atron_sensors(buf, 16, 1, &a2) == USSR_OK && a2.connectors.proximity_count == 1);
  CHECK(ussr_decode_atron_sensors(buf, 15, 9, &a2) == USSR_E_LIMIT);
  CHECK(ussr_check_sensors(3, 0, 15) == USSR_E_LIMIT && ussr_sensor_bytes(3) == 0);
  /* the connector part alone, from a block of either family */
  CHECK(ussr_decode_connector_sensors(buf, 23, USSR_FAMILY_ATRON, 8, &k) == USSR_OK);
  CHECK(k.connected == 0x03 && k.nearby == 0x07 && k.tilt[0] == -3 && k.proximity[7] == 9);
  /* M-TRAN: two joints, at most six connectors */
  memset(&m, 0, sizeof m);
  m.angle[0] = 0.25f, m.angle[1] = -1.5f, m.speed[1] = 2.0f, m.flags = USSR_MTRAN_ROTATING_1;
  m.connectors.connected = 0x20, m.connectors.proximity_count = 6, m.connectors.proximity[5] = 77;
  c = ussr_cursor(buf, sizeof buf);
  CHECK(ussr_encode_mtran_sensors(&c, &m) == USSR_OK && c.pos == 29 && buf[16] == 2 && buf[17] == 0x20);
  CHECK(ussr_decode_mtran_sensors(buf, 29, 6, &m2) == USSR_OK);
  CHECK(m2.angle[0] == 0.25f && m2.angle[1] == -1.5f && m2.speed[0] == 0 && m2.speed[1] == 2.0f);
  CHECK(m2.flags == 2 && m2.connectors.connected == 0x20 && m2.connectors.proximity[5] == 77);
  CHECK(ussr_decode_connector_sensors(buf, 29, USSR_FAMILY_MTRAN, 6, &k) == USSR_OK && k.connected == 0x20);
  CHECK(ussr_decode_mtran_sensors(buf, 29, 7, &m2) == USSR_E_LIMIT);
  CHECK(ussr_decode_mtran_sensors(buf, 15, 6, &m2) == USSR_E_SHORT);
  m.connectors.proximity_count = 7;
  c = ussr_cursor(buf, sizeof buf);
  CHECK(ussr_encode_mtran_sensors(&c, &m) == USSR_E_LIMIT);
  CHECK(strcmp(ussr_family_name(USSR_FAMILY_MTRAN), "M-TRAN") == 0 && ussr_family_connectors(USSR_FAMILY_ATRON) == 8);
}

/* ---- every row of the tables --------------------------------------------------------------------
 * Each payload's field list of protocol.h expands into a filler (a value for each field, from a
 * counter: distinct bytes in the wide numbers, small ones in u8 fields so that WELCOME's family
 * has its connectors; byte strings of up to 3 bytes) and a comparison; each message row then gets a
 * round trip, every truncation, a byte too many and every byte string over its limit. */

static const uint8_t pattern[64] = {'a', 'b', 'c', 'd', 'e', 'f', 'g', 'h', 'i', 'j', 'k', 'l', 'm', 'n', 'o', 'p'};

/* what the filler did: the counter, the payload bytes so far, and where each byte string's size is */
typedef struct {
  uint16_t k, at;
  uint8_t strings;
  struct {
    uint16_t at;          /* its size byte in the payload */
    uint8_t limit, bytes; /* its limit, and the size filled in */
  } string[4];
} Fill;

#define VALUE_U8(k) (1 + (k) % 3)
#define VALUE_I8(k) (-1 - (k) % 3)
#define VALUE_U16(k) (0x1234 + 0x0101 * (k))
#define VALUE_U32(k) (0xA1B2C3D4u + 0x01010101u * (uint32_t)(k))
#define VALUE_F32(k) (-1.5f * (float)((k) + 1))
#define VALUE_VERSION(k) USSR_PROTOCOL_VERSION
/* T is the path to the fields from x (and y): "u.hello.", "u." for a one-number payload, "" */
#define FILL_F(T, kind, name, doc) \
  x->T name = (USSR_X_CTYPE_##kind)VALUE_##kind(f->k), ++f->k, f->at = (uint16_t)(f->at + USSR_X_BYTES_##kind);
#define FILL_A(T, kind, name, count, doc)                                                          \
  {                                                                                                \
    int i_;                                                                                        \
    for (i_ = 0; i_ < (count); ++i_) x->T name[i_] = (USSR_X_CTYPE_##kind)VALUE_##kind(f->k + i_); \
    f->k = (uint16_t)(f->k + (count)), f->at = (uint16_t)(f->at + USSR_X_BYTES_##kind * (count));  \
  }
#define FILL_B(T, size, name, max, doc)                                           \
  x->T size = (uint8_t)((max) < 3 ? (max) : 3), x->T name = pattern + f->k++;     \
  f->string[f->strings].at = f->at, f->string[f->strings].limit = (uint8_t)(max); \
  f->string[f->strings++].bytes = x->T size;                                      \
  f->at = (uint16_t)(f->at + 1 + x->T size);
#define SAME_F(T, kind, name, doc) same = same && x->T name == y->T name;
#define SAME_A(T, kind, name, count, doc) same = same && memcmp(x->T name, y->T name, sizeof x->T name) == 0;
#define SAME_B(T, size, name, max, doc) \
  same = same && x->T size == y->T size && memcmp(x->T name, y->T name, x->T size) == 0;

#define HELPERS(Type, member, FIELDS, doc, path)                                              \
  static void fill_##member(UssrMessage* x, Fill* f) { FIELDS(FILL_F, FILL_A, FILL_B, path) } \
  static int same_##member(const UssrMessage* x, const UssrMessage* y) {                      \
    int same = 1;                                                                             \
    FIELDS(SAME_F, SAME_A, SAME_B, path)                                                      \
    return same;                                                                              \
  }
#define HELPERS_P(Type, member, FIELDS, doc) HELPERS(Type, member, FIELDS, doc, u.member.)
#define HELPERS_V(ctype, member, FIELDS, doc) HELPERS(ctype, member, FIELDS, doc, u.)
USSR_PAYLOADS(HELPERS_P, HELPERS_V)

static void fill_none(UssrMessage* x, Fill* f) { (void)x, (void)f; }
static int same_none(const UssrMessage* x, const UssrMessage* y) { return (void)x, (void)y, 1; }

/* one message row: m filled as f says */
static void check_row(const char* name, uint8_t direction, const UssrMessage* m, const Fill* f,
                      int (*same)(const UssrMessage*, const UssrMessage*)) {
  uint8_t buf[USSR_MAX_FRAME + 2], again[USSR_MAX_FRAME + 2], body[USSR_MAX_FRAME + 1];
  UssrCursor c = ussr_cursor(buf, sizeof buf), d = ussr_cursor(again, sizeof again);
  const UssrOpcodeInfo* e = ussr_opcode_info(m->op);
  UssrMessage back;
  uint16_t len = 0, n, fixed = f->at;
  uint8_t i;
  const int before = failures;
  for (i = 0; i < f->strings; ++i) fixed = (uint16_t)(fixed - f->string[i].bytes);
  /* its entry in the opcode table */
  CHECK(e && strcmp(e->name, name) == 0 && e->direction == direction);
  CHECK(e && e->payload == fixed && e->variable == (f->strings > 0));
  /* encoded: as long as its fields, a frame, decoded to the same message, encoded to the same bytes */
  CHECK(ussr_encode_message(&c, m) == USSR_OK && c.pos == 3 + f->at);
  CHECK(ussr_frame_peek(buf, c.pos, &len) == USSR_OK && len + 2u == c.pos && buf[2] == m->op);
  memset(&back, 0xa5, sizeof back);
  CHECK(ussr_decode_message(buf + 2, len, &back) == USSR_OK && back.op == m->op && same(m, &back));
  CHECK(ussr_encode_message(&d, &back) == USSR_OK && d.pos == c.pos && memcmp(again, buf, c.pos) == 0);
  /* every truncation is short, a byte more is long */
  memcpy(body, buf + 2, len);
  for (n = 1; n < len; ++n) CHECK(ussr_decode_message(body, n, &back) == USSR_E_SHORT);
  body[len] = 0x5a;
  CHECK(ussr_decode_message(body, (uint16_t)(len + 1), &back) == USSR_E_LONG);
  /* a byte string's size over its limit: not decoded (the fields before it are), not encoded */
  for (i = 0; i < f->strings; ++i) {
    const uint16_t at = (uint16_t)(1 + f->string[i].at); /* its size byte, after the opcode */
    UssrCursor o = ussr_cursor(again, sizeof again);
    if (f->string[i].limit == 0xff) continue;
    body[at] = (uint8_t)(f->string[i].limit + 1);
    memcpy(&back, m, sizeof back);
    CHECK(ussr_decode_message(body, len, &back) == USSR_E_LIMIT && back.op == m->op);
    CHECK(ussr_encode_message(&o, &back) == USSR_E_LIMIT);
    body[at] = buf[2 + at];
  }
  if (failures != before) fprintf(stderr, "  (in the row of %s)\n", name);
}

static void test_every_row_of_the_message_table(void) {
  const UssrOpcodeInfo* e;
  uint8_t i;
  int rows = 0;
#define ROW_M(NAME, name, code, direction, Type, member, check, doc) \
  {                                                                  \
    UssrMessage m;                                                   \
    Fill f;                                                          \
    memset(&m, 0, sizeof m), memset(&f, 0, sizeof f);                \
    m.op = code;                                                     \
    fill_##member(&m, &f);                                           \
    check_row(#NAME, direction, &m, &f, same_##member);              \
    ++rows;                                                          \
  }
#define ROW_E(NAME, name, code, direction, doc) ROW_M(NAME, name, code, direction, void, none, none, doc)
  USSR_MESSAGES(ROW_M, ROW_E)
  /* the opcode table has these rows and no other, in opcode order */
  for (i = 0; (e = ussr_opcode_at(i)) != 0; ++i) CHECK(i == 0 || e->op > ussr_opcode_at((uint8_t)(i - 1))->op);
  CHECK(i == rows);
}

/* each family's block: a round trip with and without proximity, and no other length decodes */
#define BLOCK_FILL(NAME, name, Type, FIELDS, label, doc)                                       \
  static void fill_##name(Type* x, Fill* f) {                                                  \
    FIELDS(FILL_F, FILL_A, FILL_B, )                                                           \
    USSR_FIELDS_CONNECTORS(FILL_F, FILL_A, FILL_B, connectors.)                                \
  }                                                                                            \
  static int same_##name(const Type* x, const Type* y) {                                       \
    int same = 1;                                                                              \
    FIELDS(SAME_F, SAME_A, SAME_B, )                                                           \
    USSR_FIELDS_CONNECTORS(SAME_F, SAME_A, SAME_B, connectors.)                                \
    return same && x->connectors.proximity_count == y->connectors.proximity_count &&           \
           memcmp(x->connectors.proximity, y->connectors.proximity, USSR_MAX_CONNECTORS) == 0; \
  }
USSR_FAMILIES(BLOCK_FILL)

static void test_every_family_block(void) {
#define BLOCK_ROW(NAME, name, Type, FIELDS, label, doc)                                                        \
  {                                                                                                            \
    Type s, back;                                                                                              \
    Fill f;                                                                                                    \
    uint8_t buf[USSR_MAX_SENSOR_BYTES + 2], k = USSR_##NAME##_CONNECTORS, n, proximity;                        \
    for (proximity = 0; proximity < 2; ++proximity) {                                                          \
      UssrCursor c = ussr_cursor(buf, sizeof buf);                                                             \
      memset(&s, 0, sizeof s), memset(&f, 0, sizeof f);                                                        \
      fill_##name(&s, &f);                                                                                     \
      CHECK(f.at == USSR_##NAME##_SENSOR_BYTES && ussr_sensor_bytes(USSR_FAMILY_##NAME) == f.at);              \
      CHECK(ussr_family_connectors(USSR_FAMILY_##NAME) == k &&                                                 \
            strcmp(ussr_family_name(USSR_FAMILY_##NAME), label) == 0);                                         \
      s.connectors.proximity_count = proximity ? k : 0;                                                        \
      for (n = 0; n < s.connectors.proximity_count; ++n) s.connectors.proximity[n] = (uint8_t)(200 + n);       \
      CHECK(ussr_encode_##name##_sensors(&c, &s) == USSR_OK && c.pos == f.at + s.connectors.proximity_count);  \
      memset(&back, 0xa5, sizeof back);                                                                        \
      CHECK(ussr_decode_##name##_sensors(buf, (uint8_t)c.pos, k, &back) == USSR_OK && same_##name(&s, &back)); \
    }                                                                                                          \
    for (n = 0; n <= USSR_MAX_SENSOR_BYTES + 1; ++n)                                                           \
      if (n != f.at && n != f.at + k) CHECK(ussr_decode_##name##_sensors(buf, n, k, &back) != USSR_OK);        \
    s.connectors.proximity_count = (uint8_t)(k + 1);                                                           \
    {                                                                                                          \
      UssrCursor c = ussr_cursor(buf, sizeof buf);                                                             \
      CHECK(ussr_encode_##name##_sensors(&c, &s) == USSR_E_LIMIT);                                             \
    }                                                                                                          \
  }
  USSR_FAMILIES(BLOCK_ROW)
}

int main(void) {
  test_layout_is_little_endian();
  test_round_trip();
  test_overflow_sticks();
  test_frames();
  test_every_message_has_the_documented_bytes();
  test_truncated_and_padded_payloads_are_errors();
  test_bad_fields_have_their_own_status();
  test_the_opcode_table_matches_the_codec();
  test_sensor_blocks();
  test_every_row_of_the_message_table();
  test_every_family_block();
  if (failures)
    fprintf(stderr, "%d check(s) failed\n", failures);
  else
    printf("protocol: all checks passed\n");
  return failures ? 1 : 0;
}
