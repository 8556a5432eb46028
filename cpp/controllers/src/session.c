/* SPDX-License-Identifier: MIT */
/* The session with the simulator: HELLO/WELCOME, reading and checking inbound frames, turns
 * (SLEEP, TICK, PACKET), time, sending and the message handler. Every frame goes through the
 * protocol's codec; the sensor block is kept raw for the family (the session knows none).
 * Portable: no malloc, no stdio. */
#include <string.h>

#include "sdk.h"
#include "transport.h"

UssrSession ussr_session;

/* one inbound frame (opcode + payload, plus a byte for a NUL) and one outbound frame (length +
 * opcode + payload); the output buffer also holds protocol error messages, which end the program */
static uint8_t rx[USSR_MAX_FRAME + 1];
static uint8_t tx[USSR_MAX_FRAME + 2];
static UssrCursor out;
static UssrText fail_text;

/* ---- errors ------------------------------------------------------------------------------- */

UssrText* ussr_fail_begin(void) {
  fail_text = ussr_text((char*)tx, (uint8_t)sizeof tx);
  ussr_text_str(&fail_text, USSR_DIAG("protocol error: "));
  return &fail_text;
}

void ussr_fail_end(void) { ussr_transport_exit(USSR_EXIT_PROTOCOL, fail_text.buf); }

/* the name of an opcode the simulator sends, from the protocol's table (none without diagnostics) */
static const char* op_name(uint8_t op) {
#if USSR_DIAGNOSTICS
  const UssrOpcodeInfo* e = ussr_opcode_info(op);
  return e && (e->direction & USSR_TO_CONTROLLER) ? e->name : 0;
#else
  (void)op;
  return "";
#endif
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

/* a decoder's status: anything but USSR_OK means the payload of n bytes does not match the fields */
static void check_length(int8_t status, uint8_t op, uint16_t n) {
  UssrText* t;
  if (status == USSR_OK) return;
  t = ussr_fail_begin();
  ussr_text_str(t, op_name(op));
  ussr_text_str(t, USSR_DIAG(" frame with a payload of "));
  ussr_text_int(t, n);
  ussr_text_str(t, USSR_DIAG(" bytes does not match its fields"));
  ussr_fail_end();
}

/* ---- inbound frames ----------------------------------------------------------------------- */

/* read one frame into rx and return its opcode, with its payload's size; BYE ends here */
static uint8_t read_frame(uint16_t* n) {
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
  *n = (uint16_t)(length - 1);
  if (rx[0] == USSR_OP_BYE) {
    if (ussr_decode_bye(rx + 1, *n) != USSR_OK) {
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
  UssrPacket m;
  uint16_t n;
  uint8_t op = read_frame(&n);
  int8_t s;
  if (op != USSR_OP_PACKET) fail_opcode(op, USSR_DIAG("PACKET"));
  s = ussr_decode_packet(rx + 1, n, &m);
  if (s == USSR_E_LIMIT) {
    UssrText* t = ussr_fail_begin();
    ussr_text_str(t, USSR_DIAG("PACKET of "));
    ussr_text_int(t, m.size);
    ussr_text_str(t, USSR_DIAG(" bytes is above USSR_MAX_PACKET"));
    ussr_fail_end();
  }
  check_length(s, op, n);
  if (ussr_session.handler) {
    ussr_session.in_handler = 1;
    ussr_session.handler(m.channel, m.data, m.size);
    ussr_session.in_handler = 0;
  }
}

/* the sensor block of a tick, kept raw for the family; its connector part tells which IR channels
 * have a receiver */
static void take_sensors(const UssrTick* m) {
  UssrSession* s = &ussr_session;
  UssrConnectorSensors con;
  UssrText* t;
  /* a family this SDK does not know has nothing to decode */
  if (!ussr_sensor_bytes(s->family)) return;
  if (ussr_decode_connector_sensors(m->sensors, m->sensor_size, s->family, s->connectors, &con) != USSR_OK) {
    t = ussr_fail_begin();
    ussr_text_str(t, USSR_DIAG("TICK sensor block of "));
    ussr_text_int(t, m->sensor_size);
    ussr_text_str(t, USSR_DIAG(" bytes, expected "));
    ussr_text_int(t, ussr_sensor_bytes(s->family));
    ussr_text_str(t, USSR_DIAG(" or "));
    ussr_text_int(t, ussr_sensor_bytes(s->family) + s->connectors);
    ussr_text_str(t, USSR_DIAG(" for an "));
    ussr_text_str(t, USSR_DIAG(ussr_family_name(s->family)));
    ussr_fail_end();
  }
  /* a connected partner counts as a receiver even if the simulator calls it not nearby */
  s->reach = (uint8_t)(con.nearby | con.connected);
  s->reach_known = 1;
  s->sensor_size = m->sensor_size;
  memcpy(s->sensors, m->sensors, m->sensor_size);
  s->fresh = 1;
}

/* wait for the next TICK: time, sensors, then its packets; the turn starts here */
static void await_tick(void) {
  UssrTick m;
  uint16_t n;
  uint8_t op = read_frame(&n);
  if (op != USSR_OP_TICK) fail_opcode(op, USSR_DIAG("TICK"));
  check_length(ussr_decode_tick(rx + 1, n, &m), op, n);
  ussr_session.time = m.time;
  take_sensors(&m);
  ussr_session.motion = 0;
  while (m.packets--) read_packet();
}

/* ---- outbound frames ---------------------------------------------------------------------- */

UssrCursor* ussr_out(void) {
  out.data = tx, out.size = (uint16_t)sizeof tx, out.pos = 0, out.status = USSR_OK;
  return &out;
}

/* queue without the session check (HELLO and BYE) */
static int8_t out_queue(int8_t status) {
  if (status != USSR_OK) return USSR_E_SIZE;
  ussr_transport_write(tx, out.pos);
  return USSR_OK;
}

int8_t ussr_out_end(int8_t status) { return ussr_session.open ? out_queue(status) : USSR_E_CLOSED; }

int8_t ussr_out_end_motion(int8_t status) {
  int8_t s = ussr_out_end(status);
  if (s == USSR_OK) ussr_session.motion = 1;
  return s;
}

/* ---- session ------------------------------------------------------------------------------ */

/* the simulator said no: report its reason */
static int8_t refused(uint16_t n) {
  UssrString m;
  UssrText t;
  check_length(ussr_decode_refuse(rx + 1, n, &m), USSR_OP_REFUSE, n);
  /* build the note in tx, which is free until the next command */
  t = ussr_text((char*)tx, (uint8_t)sizeof tx);
  ussr_text_str(&t, USSR_DIAG("the simulator refused the session: "));
  rx[2 + m.size] = 0; /* the reason starts at rx + 2; rx has room for a NUL after it */
  ussr_text_str(&t, (const char*)m.text);
  ussr_transport_note(t.buf);
  return USSR_E_REFUSED;
}

/* a string field of WELCOME, copied and NUL-terminated */
static void copy_string(char* dst, const uint8_t* src, uint8_t n) {
  uint8_t i;
  for (i = 0; i < n; ++i) dst[i] = (char)src[i];
  dst[n] = 0;
}

/* a WELCOME string field above its limit */
static void fail_long(const char* what, uint8_t n) {
  UssrText* t = ussr_fail_begin();
  ussr_text_str(t, USSR_DIAG("WELCOME "));
  ussr_text_str(t, what);
  ussr_text_str(t, USSR_DIAG(" of "));
  ussr_text_int(t, n);
  ussr_text_str(t, USSR_DIAG(" bytes is too long"));
  ussr_fail_end();
}

/* the session facts, once the version is known to match */
static void welcome(const UssrWelcome* m, int8_t status, uint16_t n) {
  UssrSession* s = &ussr_session;
  if (status == USSR_E_LIMIT) {
    if (m->name_size > USSR_MAX_NAME) fail_long(USSR_DIAG("name"), m->name_size);
    if (m->args_size > USSR_MAX_ARGS) fail_long(USSR_DIAG("argument string"), m->args_size);
    {
      /* the strings fit, so the connectors are more than the family has */
      UssrText* t = ussr_fail_begin();
      ussr_text_str(t, USSR_DIAG("WELCOME gives an "));
      ussr_text_str(t, USSR_DIAG(ussr_family_name(m->family)));
      ussr_text_str(t, USSR_DIAG(" "));
      ussr_text_int(t, m->connectors);
      ussr_text_str(t, USSR_DIAG(" connectors"));
      ussr_fail_end();
    }
  }
  check_length(status, USSR_OP_WELCOME, n);
  s->module_id = m->module;
  s->module_count = m->module_count;
  s->time = m->time;
  s->family = m->family;
  s->connectors = m->connectors;
  s->joints = m->joints;
  copy_string(s->name, m->name, m->name_size);
  copy_string(s->args, m->args, m->args_size);
  ussr_random_seed(m->seed);
}

int8_t ussr_init(void) {
  UssrSession* s = &ussr_session;
  UssrHello hello;
  UssrWelcome w;
  uint8_t token[USSR_MAX_TOKEN], op;
  uint16_t n;
  int8_t st;
  if (s->open) return USSR_OK;
  s->family = 0, s->reach_known = 0, s->sense = 0, s->fresh = 0, s->sensor_size = 0;
  /* HELLO: our version, the module we would like and the token that proves it is ours */
  hello.version = USSR_PROTOCOL_VERSION;
  hello.module = ussr_transport_open();
  hello.token_size = ussr_transport_token(token, sizeof token);
  hello.token = token;
  out_queue(ussr_encode_hello(ussr_out(), &hello));
  ussr_transport_flush();
  /* WELCOME, or REFUSE and the simulator closes */
  op = read_frame(&n);
  if (op == USSR_OP_REFUSE) return refused(n);
  if (op != USSR_OP_WELCOME) fail_opcode(op, USSR_DIAG("WELCOME or REFUSE"));
  st = ussr_decode_welcome(rx + 1, n, &w);
  if (st == USSR_E_OTHER_VERSION) {
    UssrText t = ussr_text((char*)rx, (uint8_t)sizeof rx);
    ussr_text_str(&t, USSR_DIAG("the simulator speaks protocol version "));
    ussr_text_int(&t, w.version);
    ussr_text_str(&t, USSR_DIAG(", this controller "));
    ussr_text_int(&t, USSR_PROTOCOL_VERSION);
    ussr_transport_note(t.buf);
    out_queue(ussr_encode_bye(ussr_out()));
    ussr_transport_flush();
    return USSR_E_VERSION;
  }
  welcome(&w, st, n);
  /* the first turn starts with the first tick */
  s->open = 1;
  await_tick();
  return USSR_OK;
}

void ussr_bye(void) {
  if (ussr_session.open) {
    out_queue(ussr_encode_bye(ussr_out()));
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

uint32_t ussr_time_add(uint32_t t0, uint32_t dt) { return t0 > USSR_FOREVER - dt ? USSR_FOREVER : t0 + dt; }

int8_t ussr_turn_check(void) {
  if (!ussr_session.open)
    ussr_transport_exit(USSR_EXIT_SETUP, USSR_DIAG("a controller waited without a session (did ussr_init fail?)"));
  return ussr_session.in_handler ? USSR_E_BUSY : USSR_OK;
}

uint8_t ussr_wake_flags(void) { return ussr_session.handler ? USSR_SLEEP_WAKE_ON_PACKET : 0; }

void ussr_turn_end(uint32_t wake, uint8_t flags) {
  UssrSleep m;
  m.wake = wake, m.flags = flags;
  out_queue(ussr_encode_sleep(ussr_out(), &m));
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
  UssrPacket m;
  if (!s->open) return USSR_E_CLOSED;
  if (channel != USSR_CHANNEL_RADIO && channel >= s->connectors) return USSR_E_ARG;
  if (!data) return USSR_E_ARG;
  if (size == 0 || size > USSR_MAX_PACKET) return USSR_E_SIZE;
  if (channel != USSR_CHANNEL_RADIO && s->reach_known && channel < 8 && !((s->reach >> channel) & 1))
    return USSR_E_NO_NEIGHBOUR;
  m.channel = channel, m.size = size, m.data = data;
  return ussr_out_end(ussr_encode_send(ussr_out(), &m));
}

void ussr_set_message_handler(UssrMessageHandler handler) { ussr_session.handler = handler; }

/* ---- logging ------------------------------------------------------------------------------ */

int8_t ussr_log(const char* text) {
  UssrString m;
  size_t n = text ? strlen(text) : 0;
  if (!ussr_session.open) return USSR_E_CLOSED;
  m.size = (uint8_t)(n > USSR_MAX_LOG ? USSR_MAX_LOG : n);
  m.text = (const uint8_t*)text;
  return ussr_out_end(ussr_encode_log(ussr_out(), &m));
}

int8_t ussr_log_int(const char* label, int32_t value) {
  char buf[72];
  UssrText t = ussr_text(buf, (uint8_t)sizeof buf);
  ussr_text_str(&t, label);
  ussr_text_int(&t, value);
  return ussr_log(buf);
}

/* ---- helpers ------------------------------------------------------------------------------ */

void ussr_zero(void* p, uint16_t n) {
  uint8_t* b = (uint8_t*)p;
  while (n--) *b++ = 0;
}
