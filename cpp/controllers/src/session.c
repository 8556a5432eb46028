/* SPDX-License-Identifier: MIT */
/* The session with the simulator: HELLO/WELCOME, reading and checking inbound frames, turns
 * (SLEEP, TICK, PACKET), time, sending and the message handler. Portable: no malloc, no stdio. */
#include <string.h>

#include "sdk.h"
#include "transport.h"
#include "ussr/atron.h"
#include "ussr/mtran.h"

UssrSession ussr_session;

/* one inbound frame (opcode + payload, plus a byte for a NUL) and one outbound frame (length +
 * opcode + payload); the output buffer also holds protocol error messages, which end the program */
static uint8_t rx[USSR_MAX_FRAME + 1];
static uint8_t tx[USSR_MAX_FRAME + 2];
static UssrCursor out;
static uint16_t out_start;
static UssrText fail_text;

/* ---- errors ------------------------------------------------------------------------------- */

UssrText* ussr_fail_begin(void) {
  fail_text = ussr_text((char*)tx, (uint8_t)sizeof tx);
  ussr_text_str(&fail_text, USSR_DIAG("protocol error: "));
  return &fail_text;
}

void ussr_fail_end(void) { ussr_transport_exit(USSR_EXIT_PROTOCOL, fail_text.buf); }

static const char* op_name(uint8_t op) {
  switch (op) {
    case USSR_OP_WELCOME: return USSR_DIAG("WELCOME");
    case USSR_OP_REFUSE: return USSR_DIAG("REFUSE");
    case USSR_OP_TICK: return USSR_DIAG("TICK");
    case USSR_OP_PACKET: return USSR_DIAG("PACKET");
    default: return 0;
  }
}

/* an opcode that may not come here */
static void fail_opcode(uint8_t op, const char* expected) {
  UssrText* t = ussr_fail_begin();
  ussr_text_str(t, USSR_DIAG("unexpected opcode 0x"));
  ussr_text_hex(t, op, 2);
  if (op_name(op)) {
    ussr_text_str(t, USSR_DIAG(" ("));
    ussr_text_str(t, op_name(op));
    ussr_text_str(t, USSR_DIAG(")"));
  }
  ussr_text_str(t, USSR_DIAG(" from the simulator, expected "));
  ussr_text_str(t, expected);
  ussr_fail_end();
}

/* the payload must have been read exactly, without running short */
static void check_length(const UssrCursor* c, uint8_t op) {
  UssrText* t;
  if (c->status == USSR_OK && c->pos == c->size) return;
  t = ussr_fail_begin();
  ussr_text_str(t, op_name(op));
  ussr_text_str(t, USSR_DIAG(" frame with a payload of "));
  ussr_text_int(t, c->size);
  ussr_text_str(t, USSR_DIAG(" bytes does not match its fields"));
  ussr_fail_end();
}

/* ---- inbound frames ----------------------------------------------------------------------- */

/* read one frame into rx and return its opcode, with a cursor over the payload; BYE ends here */
static uint8_t read_frame(UssrCursor* payload) {
  uint8_t head[2];
  uint16_t length = 0;
  ussr_transport_read(head, 2);
  if (ussr_frame_peek(head, 2, &length) == USSR_E_FRAME) {
    UssrText* t = ussr_fail_begin();
    ussr_text_str(t, USSR_DIAG("frame length "));
    ussr_text_int(t, (int32_t)(head[0] | (head[1] << 8)));
    ussr_text_str(t, USSR_DIAG(" from the simulator is not in 1.."));
    ussr_text_int(t, USSR_MAX_FRAME);
    ussr_fail_end();
  }
  ussr_transport_read(rx, length);
  *payload = ussr_cursor(rx + 1, (uint16_t)(length - 1));
  if (rx[0] == USSR_OP_BYE) {
    if (length != 1) {
      UssrText* t = ussr_fail_begin();
      ussr_text_str(t, USSR_DIAG("BYE frame with a payload"));
      ussr_fail_end();
    }
    ussr_transport_exit(USSR_EXIT_OK, 0);
  }
  return rx[0];
}

/* one PACKET: hand it to the handler, whose commands join the current turn */
static void read_packet(void) {
  UssrCursor c;
  uint8_t op = read_frame(&c), channel, size;
  if (op != USSR_OP_PACKET) fail_opcode(op, USSR_DIAG("PACKET"));
  channel = ussr_get_u8(&c);
  size = ussr_get_u8(&c);
  if (size > USSR_MAX_PACKET) {
    UssrText* t = ussr_fail_begin();
    ussr_text_str(t, USSR_DIAG("PACKET of "));
    ussr_text_int(t, size);
    ussr_text_str(t, USSR_DIAG(" bytes is above USSR_MAX_PACKET"));
    ussr_fail_end();
  }
  c.pos = (uint16_t)(c.pos + size);
  check_length(&c, op);
  if (ussr_session.handler) {
    ussr_session.in_handler = 1;
    ussr_session.handler(channel, rx + 3, size);
    ussr_session.in_handler = 0;
  }
}

/* wait for the next TICK: time, sensors of the family, then its packets; the turn starts here */
static void await_tick(void) {
  UssrCursor c, block;
  uint8_t op = read_frame(&c), packets, length;
  if (op != USSR_OP_TICK) fail_opcode(op, USSR_DIAG("TICK"));
  ussr_session.time = ussr_get_u32(&c);
  packets = ussr_get_u8(&c);
  length = ussr_get_u8(&c);
  block = ussr_cursor(c.data + c.pos, length);
  c.pos = (uint16_t)(c.pos + length);
  check_length(&c, op);
  if (ussr_session.family == USSR_FAMILY_ATRON) ussr_atron_sensors(&block, length);
  else if (ussr_session.family == USSR_FAMILY_MTRAN) ussr_mtran_sensors(&block, length);
  ussr_session.motion = 0;
  while (packets--) read_packet();
}

/* ---- outbound frames ---------------------------------------------------------------------- */

UssrCursor* ussr_out_begin(UssrOpcode op) {
  out = ussr_cursor(tx, (uint16_t)sizeof tx);
  out_start = ussr_frame_begin(&out, op);
  return &out;
}

/* queue without the session check (HELLO and BYE) */
static int8_t out_queue(void) {
  if (ussr_frame_end(&out, out_start) != USSR_OK) return USSR_E_SIZE;
  ussr_transport_write(tx, out.pos);
  return USSR_OK;
}

int8_t ussr_out_end(void) { return ussr_session.open ? out_queue() : USSR_E_CLOSED; }

int8_t ussr_out_end_motion(void) {
  int8_t s = ussr_out_end();
  if (s == USSR_OK) ussr_session.motion = 1;
  return s;
}

/* ---- session ------------------------------------------------------------------------------ */

/* the simulator said no: report its reason */
static int8_t refused(UssrCursor* c) {
  uint8_t n = ussr_get_u8(c);
  UssrText t;
  c->pos = (uint16_t)(c->pos + n);
  check_length(c, USSR_OP_REFUSE);
  /* build the note in tx, which is free until the next command */
  t = ussr_text((char*)tx, (uint8_t)sizeof tx);
  ussr_text_str(&t, USSR_DIAG("the simulator refused the session: "));
  rx[2 + n] = 0; /* the reason starts at rx + 2; rx has room for a NUL after it */
  ussr_text_str(&t, (const char*)rx + 2);
  ussr_transport_note(t.buf);
  return USSR_E_REFUSED;
}

/* a string field of WELCOME: u8 length, bytes, at most max bytes */
static void get_string(UssrCursor* c, char* dst, uint8_t max, const char* what) {
  uint8_t n = ussr_get_u8(c);
  if (n > max) {
    UssrText* t = ussr_fail_begin();
    ussr_text_str(t, USSR_DIAG("WELCOME "));
    ussr_text_str(t, what);
    ussr_text_str(t, USSR_DIAG(" of "));
    ussr_text_int(t, n);
    ussr_text_str(t, USSR_DIAG(" bytes is too long"));
    ussr_fail_end();
  }
  ussr_get_bytes(c, (uint8_t*)dst, n);
  dst[c->status == USSR_OK ? n : 0] = 0;
}

/* the session facts, once the version is known to match */
static void welcome(UssrCursor* c) {
  UssrSession* s = &ussr_session;
  uint32_t seed;
  s->module_id = ussr_get_u16(c);
  s->module_count = ussr_get_u16(c);
  seed = ussr_get_u32(c);
  s->time = ussr_get_u32(c);
  s->family = ussr_get_u8(c);
  s->connectors = ussr_get_u8(c);
  s->joints = ussr_get_u8(c);
  get_string(c, s->name, USSR_MAX_NAME, USSR_DIAG("name"));
  get_string(c, s->args, USSR_MAX_ARGS, USSR_DIAG("argument string"));
  check_length(c, USSR_OP_WELCOME);
  if ((s->family == USSR_FAMILY_ATRON && s->connectors > ATRON_CONNECTORS) ||
      (s->family == USSR_FAMILY_MTRAN && s->connectors > MTRAN_CONNECTORS)) {
    UssrText* t = ussr_fail_begin();
    ussr_text_str(t, s->family == USSR_FAMILY_ATRON ? USSR_DIAG("WELCOME gives an ATRON ") : USSR_DIAG("WELCOME gives an M-TRAN "));
    ussr_text_int(t, s->connectors);
    ussr_text_str(t, USSR_DIAG(" connectors"));
    ussr_fail_end();
  }
  ussr_random_seed(seed);
}

int8_t ussr_init(void) {
  UssrCursor* w;
  UssrCursor c;
  uint8_t op;
  uint16_t want, version;
  uint8_t token[USSR_MAX_TOKEN], token_len;
  if (ussr_session.open) return USSR_OK;
  ussr_session.family = 0, ussr_session.reach_known = 0;
  ussr_atron_reset();
  ussr_mtran_reset();
  /* HELLO: our version, the module we would like and the token that proves it is ours */
  want = ussr_transport_open();
  token_len = ussr_transport_token(token, sizeof token);
  w = ussr_out_begin(USSR_OP_HELLO);
  ussr_put_u16(w, USSR_PROTOCOL_VERSION);
  ussr_put_u16(w, want);
  ussr_put_u8(w, token_len);
  ussr_put_bytes(w, token, token_len);
  out_queue();
  ussr_transport_flush();
  /* WELCOME, or REFUSE and the simulator closes */
  op = read_frame(&c);
  if (op == USSR_OP_REFUSE) return refused(&c);
  if (op != USSR_OP_WELCOME) fail_opcode(op, USSR_DIAG("WELCOME or REFUSE"));
  version = ussr_get_u16(&c);
  if (version != USSR_PROTOCOL_VERSION) {
    UssrText t = ussr_text((char*)rx, (uint8_t)sizeof rx);
    ussr_text_str(&t, USSR_DIAG("the simulator speaks protocol version "));
    ussr_text_int(&t, version);
    ussr_text_str(&t, USSR_DIAG(", this controller "));
    ussr_text_int(&t, USSR_PROTOCOL_VERSION);
    ussr_transport_note(t.buf);
    ussr_out_begin(USSR_OP_BYE);
    out_queue();
    ussr_transport_flush();
    return USSR_E_VERSION;
  }
  welcome(&c);
  /* the first turn starts with the first tick */
  ussr_session.open = 1;
  await_tick();
  return USSR_OK;
}

void ussr_bye(void) {
  if (ussr_session.open) {
    ussr_out_begin(USSR_OP_BYE);
    out_queue();
    ussr_session.open = 0;
  }
  ussr_transport_exit(USSR_EXIT_OK, 0);
}

/* ---- module facts ------------------------------------------------------------------------- */

uint16_t ussr_module_id(void) { return ussr_session.module_id; }
uint16_t ussr_module_count(void) { return ussr_session.module_count; }
const char* ussr_module_name(void) { return ussr_session.name; }
uint8_t ussr_family(void) { return ussr_session.family; }
uint8_t ussr_connector_count(void) { return ussr_session.connectors; }
uint8_t ussr_joint_count(void) { return ussr_session.joints; }
const char* ussr_args(void) { return ussr_session.args; }

/* ---- turns and time ----------------------------------------------------------------------- */

uint32_t ussr_time_ms(void) { return ussr_session.time; }

uint32_t ussr_time_add(uint32_t t0, uint32_t dt) {
  return t0 > USSR_FOREVER - dt ? USSR_FOREVER : t0 + dt;
}

int8_t ussr_turn_check(void) {
  if (!ussr_session.open)
    ussr_transport_exit(USSR_EXIT_SETUP,
                        USSR_DIAG("a controller waited without a session (did ussr_init fail?)"));
  return ussr_session.in_handler ? USSR_E_BUSY : USSR_OK;
}

uint8_t ussr_wake_flags(void) { return ussr_session.handler ? USSR_SLEEP_WAKE_ON_PACKET : 0; }

void ussr_turn_end(uint32_t wake, uint8_t flags) {
  UssrCursor* c = ussr_out_begin(USSR_OP_SLEEP);
  ussr_put_u32(c, wake);
  ussr_put_u8(c, flags);
  out_queue();
  ussr_transport_flush();
  await_tick();
}

int8_t ussr_delay_until(uint32_t t) {
  int8_t s = ussr_turn_check();
  if (s != USSR_OK) return s;
  /* a packet may wake us early: handle it and sleep again, unless the handler called ussr_wake */
  ussr_session.woken = 0;
  do ussr_turn_end(t, ussr_wake_flags());
  while (ussr_session.time < t && !ussr_session.woken);
  return ussr_take_woken();
}

void ussr_wake(void) { ussr_session.woken = 1; }

int8_t ussr_take_woken(void) {
  int8_t s = ussr_session.woken ? USSR_WOKEN : USSR_OK;
  ussr_session.woken = 0;
  return s;
}

int8_t ussr_delay(uint32_t ms) {
  int8_t s = ussr_turn_check();
  return s != USSR_OK ? s : ussr_delay_until(ussr_time_add(ussr_session.time, ms));
}

int8_t ussr_yield(void) {
  int8_t s = ussr_turn_check();
  if (s == USSR_OK) ussr_turn_end(ussr_session.time, ussr_wake_flags());
  return s;
}

/* ---- messages ----------------------------------------------------------------------------- */

int8_t ussr_send(uint8_t channel, const uint8_t* data, uint8_t size) {
  UssrSession* s = &ussr_session;
  UssrCursor* c;
  if (!s->open) return USSR_E_CLOSED;
  if (channel != USSR_CHANNEL_RADIO && channel >= s->connectors) return USSR_E_ARG;
  if (!data) return USSR_E_ARG;
  if (size == 0 || size > USSR_MAX_PACKET) return USSR_E_SIZE;
  if (channel != USSR_CHANNEL_RADIO && s->reach_known && channel < 8 && !((s->reach >> channel) & 1))
    return USSR_E_NO_NEIGHBOUR;
  c = ussr_out_begin(USSR_OP_SEND);
  ussr_put_u8(c, channel);
  ussr_put_u8(c, size);
  ussr_put_bytes(c, data, size);
  return ussr_out_end();
}

void ussr_set_message_handler(UssrMessageHandler handler) { ussr_session.handler = handler; }

/* ---- logging ------------------------------------------------------------------------------ */

int8_t ussr_log(const char* text) {
  UssrCursor* c;
  size_t n = text ? strlen(text) : 0;
  if (n > USSR_MAX_LOG) n = USSR_MAX_LOG;
  if (!ussr_session.open) return USSR_E_CLOSED;
  c = ussr_out_begin(USSR_OP_LOG);
  ussr_put_u8(c, (uint8_t)n);
  if (n) ussr_put_bytes(c, (const uint8_t*)text, (uint16_t)n);
  return ussr_out_end();
}

int8_t ussr_log_int(const char* label, int32_t value) {
  char buf[72];
  UssrText t = ussr_text(buf, (uint8_t)sizeof buf);
  ussr_text_str(&t, label);
  ussr_text_int(&t, value);
  return ussr_log(buf);
}

/* ---- helpers of the family parsers -------------------------------------------------------- */

void ussr_check_sensor_length(uint8_t length, uint8_t base, const char* family) {
  uint8_t n = ussr_session.connectors;
  UssrText* t;
  if (length == base || length == base + n) return;
  t = ussr_fail_begin();
  ussr_text_str(t, USSR_DIAG("TICK sensor block of "));
  ussr_text_int(t, length);
  ussr_text_str(t, USSR_DIAG(" bytes, expected "));
  ussr_text_int(t, base);
  ussr_text_str(t, USSR_DIAG(" or "));
  ussr_text_int(t, base + n);
  ussr_text_str(t, USSR_DIAG(" for "));
  ussr_text_str(t, family);
  ussr_fail_end();
}

void ussr_zero(void* p, uint16_t n) {
  uint8_t* b = (uint8_t*)p;
  while (n--) *b++ = 0;
}
