/* SPDX-License-Identifier: MIT */
/* The wire protocol's codec: explicit little-endian bytes, never a memcpy of a struct, no malloc,
 * no stdio. Every frame of the protocol is encoded and decoded here and nowhere else. */
#include "protocol.h"

#include <string.h>

UssrCursor ussr_cursor(uint8_t* data, uint16_t size) {
  UssrCursor c;
  c.data = data, c.size = size, c.pos = 0, c.status = USSR_OK;
  return c;
}

/* room for n more bytes, else mark the cursor */
static int room(UssrCursor* c, uint16_t n, int8_t err) {
  if (c->status != USSR_OK) return 0;
  if ((uint32_t)c->pos + n > c->size) {
    c->status = err;
    return 0;
  }
  return 1;
}

void ussr_put_u8(UssrCursor* c, uint8_t v) {
  if (room(c, 1, USSR_E_SPACE)) c->data[c->pos++] = v;
}

void ussr_put_u16(UssrCursor* c, uint16_t v) {
  if (!room(c, 2, USSR_E_SPACE)) return;
  c->data[c->pos++] = (uint8_t)(v & 0xff);
  c->data[c->pos++] = (uint8_t)(v >> 8);
}

void ussr_put_u32(UssrCursor* c, uint32_t v) {
  int i;
  if (!room(c, 4, USSR_E_SPACE)) return;
  for (i = 0; i < 4; ++i) c->data[c->pos++] = (uint8_t)((v >> (8 * i)) & 0xff);
}

void ussr_put_i8(UssrCursor* c, int8_t v) { ussr_put_u8(c, (uint8_t)v); }

void ussr_put_f32(UssrCursor* c, float v) {
  /* the float's bit pattern, assuming IEEE-754 binary32 on every target (true for avr-gcc and ARM) */
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  ussr_put_u32(c, bits);
}

void ussr_put_bytes(UssrCursor* c, const uint8_t* p, uint16_t n) {
  if (!room(c, n, USSR_E_SPACE)) return;
  memcpy(c->data + c->pos, p, n);
  c->pos = (uint16_t)(c->pos + n);
}

uint8_t ussr_get_u8(UssrCursor* c) { return room(c, 1, USSR_E_SHORT) ? c->data[c->pos++] : 0; }

uint16_t ussr_get_u16(UssrCursor* c) {
  uint16_t v;
  if (!room(c, 2, USSR_E_SHORT)) return 0;
  v = (uint16_t)(c->data[c->pos] | (c->data[c->pos + 1] << 8));
  c->pos = (uint16_t)(c->pos + 2);
  return v;
}

uint32_t ussr_get_u32(UssrCursor* c) {
  uint32_t v = 0;
  int i;
  if (!room(c, 4, USSR_E_SHORT)) return 0;
  for (i = 0; i < 4; ++i) v |= (uint32_t)c->data[c->pos++] << (8 * i);
  return v;
}

int8_t ussr_get_i8(UssrCursor* c) { return (int8_t)ussr_get_u8(c); }

float ussr_get_f32(UssrCursor* c) {
  uint32_t bits = ussr_get_u32(c);
  float v;
  memcpy(&v, &bits, sizeof v);
  return v;
}

void ussr_get_bytes(UssrCursor* c, uint8_t* p, uint16_t n) {
  if (!room(c, n, USSR_E_SHORT)) return;
  memcpy(p, c->data + c->pos, n);
  c->pos = (uint16_t)(c->pos + n);
}

uint16_t ussr_frame_begin(UssrCursor* c, UssrOpcode op) {
  uint16_t start = c->pos;
  ussr_put_u16(c, 0);
  ussr_put_u8(c, (uint8_t)op);
  return start;
}

int8_t ussr_frame_end(UssrCursor* c, uint16_t start) {
  uint16_t length;
  if (c->status != USSR_OK) return c->status;
  length = (uint16_t)(c->pos - start - 2);
  if (length == 0 || length > USSR_MAX_FRAME) return c->status = USSR_E_FRAME;
  c->data[start] = (uint8_t)(length & 0xff);
  c->data[start + 1] = (uint8_t)(length >> 8);
  return USSR_OK;
}

int8_t ussr_frame_peek(const uint8_t* data, uint16_t n, uint16_t* length) {
  uint16_t len;
  if (n < 2) return USSR_E_SHORT;
  len = (uint16_t)(data[0] | (data[1] << 8));
  if (len == 0 || len > USSR_MAX_FRAME) return USSR_E_FRAME;
  *length = len;
  return (uint32_t)n < (uint32_t)len + 2 ? USSR_E_SHORT : USSR_OK;
}

/* ---- status texts and the opcode table ---------------------------------------------------- */

const char* ussr_status_text(int8_t status) {
  switch (status) {
    case USSR_OK: return "ok";
    case USSR_E_SPACE: return "the buffer is too small";
    case USSR_E_SHORT: return "the payload ends inside a field";
    case USSR_E_FRAME: return "the frame length is not in 1..192";
    case USSR_E_LONG: return "bytes are left after the last field";
    case USSR_E_LIMIT: return "a length or count is out of its range";
    case USSR_E_OPCODE: return "the opcode is unknown or not the expected one";
    case USSR_E_OTHER_VERSION: return "another protocol version";
    default: return "unknown status";
  }
}

/* payload: the bytes of the fixed fields, the whole payload unless variable (protocol.h) */
static const UssrOpcodeInfo opcodes[] = {
    {USSR_OP_HELLO, USSR_TO_SIMULATOR, 5, 1, "HELLO"},
    {USSR_OP_WELCOME, USSR_TO_CONTROLLER, 19, 1, "WELCOME"},
    {USSR_OP_REFUSE, USSR_TO_CONTROLLER, 1, 1, "REFUSE"},
    {USSR_OP_TICK, USSR_TO_CONTROLLER, 6, 1, "TICK"},
    {USSR_OP_PACKET, USSR_TO_CONTROLLER, 2, 1, "PACKET"},
    {USSR_OP_SLEEP, USSR_TO_SIMULATOR, 5, 0, "SLEEP"},
    {USSR_OP_ROTATE_TO, USSR_TO_SIMULATOR, 6, 0, "ROTATE_TO"},
    {USSR_OP_ROTATE_CONTINUOUS, USSR_TO_SIMULATOR, 5, 0, "ROTATE_CONTINUOUS"},
    {USSR_OP_STOP, USSR_TO_SIMULATOR, 1, 0, "STOP"},
    {USSR_OP_CONNECT, USSR_TO_SIMULATOR, 1, 0, "CONNECT"},
    {USSR_OP_DISCONNECT, USSR_TO_SIMULATOR, 1, 0, "DISCONNECT"},
    {USSR_OP_SEND, USSR_TO_SIMULATOR, 2, 1, "SEND"},
    {USSR_OP_LOG, USSR_TO_SIMULATOR, 1, 1, "LOG"},
    {USSR_OP_SENSE, USSR_TO_SIMULATOR, 1, 0, "SENSE"},
    {USSR_OP_BYE, USSR_TO_SIMULATOR | USSR_TO_CONTROLLER, 0, 0, "BYE"},
};

const UssrOpcodeInfo* ussr_opcode_at(uint8_t i) {
  return i < sizeof opcodes / sizeof opcodes[0] ? &opcodes[i] : 0;
}

const UssrOpcodeInfo* ussr_opcode_info(uint8_t op) {
  const UssrOpcodeInfo* e;
  uint8_t i;
  for (i = 0; (e = ussr_opcode_at(i)) != 0; ++i)
    if (e->op == op) return e;
  return 0;
}

/* ---- helpers of the message codecs -------------------------------------------------------- */

/* a cursor for reading a payload (the get functions never write through it) */
static UssrCursor reader(const uint8_t* p, uint16_t n) { return ussr_cursor((uint8_t*)p, n); }

/* the status of a decode that has read every field: the cursor's, or USSR_E_LONG if bytes are left */
static int8_t done(const UssrCursor* c) {
  if (c->status != USSR_OK) return c->status;
  return c->pos == c->size ? USSR_OK : USSR_E_LONG;
}

/* mark the cursor with an error unless it has one */
static void fail(UssrCursor* c, int8_t status) {
  if (c->status == USSR_OK) c->status = status;
}

/* a byte string: u8 size (min..max), then the bytes */
static void put_string(UssrCursor* c, uint8_t size, const uint8_t* data, uint8_t min, uint8_t max) {
  if (size < min || size > max) {
    fail(c, USSR_E_LIMIT);
    return;
  }
  ussr_put_u8(c, size);
  if (size) ussr_put_bytes(c, data, size);
}

/* read a byte string in place: its size (checked against min..max first), then skip its bytes */
static void get_string(UssrCursor* c, uint8_t* size, const uint8_t** data, uint8_t min, uint8_t max) {
  *size = ussr_get_u8(c);
  *data = c->data + c->pos;
  if (c->status != USSR_OK) return;
  if (*size < min || *size > max) {
    fail(c, USSR_E_LIMIT);
    return;
  }
  if ((uint32_t)c->pos + *size > c->size) {
    fail(c, USSR_E_SHORT);
    return;
  }
  c->pos = (uint16_t)(c->pos + *size);
}

/* the version field that starts HELLO and WELCOME: USSR_E_OTHER_VERSION if it is not ours */
static int8_t get_version(UssrCursor* c, uint16_t* version) {
  *version = ussr_get_u16(c);
  if (c->status != USSR_OK) return c->status;
  return *version == USSR_PROTOCOL_VERSION ? USSR_OK : USSR_E_OTHER_VERSION;
}

/* ---- session messages --------------------------------------------------------------------- */

int8_t ussr_encode_hello(UssrCursor* c, const UssrHello* m) {
  uint16_t start = ussr_frame_begin(c, USSR_OP_HELLO);
  ussr_put_u16(c, m->version);
  ussr_put_u16(c, m->module);
  put_string(c, m->token_size, m->token, 0, USSR_MAX_TOKEN);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_hello(const uint8_t* p, uint16_t n, UssrHello* m) {
  UssrCursor c = reader(p, n);
  int8_t s = get_version(&c, &m->version);
  if (s != USSR_OK) return s;
  m->module = ussr_get_u16(&c);
  get_string(&c, &m->token_size, &m->token, 0, USSR_MAX_TOKEN);
  return done(&c);
}

int8_t ussr_encode_welcome(UssrCursor* c, const UssrWelcome* m) {
  uint16_t start = ussr_frame_begin(c, USSR_OP_WELCOME);
  ussr_put_u16(c, m->version);
  ussr_put_u16(c, m->module);
  ussr_put_u16(c, m->module_count);
  ussr_put_u32(c, m->seed);
  ussr_put_u32(c, m->time);
  ussr_put_u8(c, m->family);
  ussr_put_u8(c, m->connectors);
  ussr_put_u8(c, m->joints);
  put_string(c, m->name_size, m->name, 0, USSR_MAX_NAME);
  put_string(c, m->args_size, m->args, 0, USSR_MAX_ARGS);
  /* a known family has at most its connectors, any family at most USSR_MAX_CONNECTORS */
  if (m->connectors > (ussr_family_connectors(m->family) ? ussr_family_connectors(m->family) : USSR_MAX_CONNECTORS))
    fail(c, USSR_E_LIMIT);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_welcome(const uint8_t* p, uint16_t n, UssrWelcome* m) {
  UssrCursor c = reader(p, n);
  uint8_t most;
  int8_t s = get_version(&c, &m->version);
  if (s != USSR_OK) return s;
  m->module = ussr_get_u16(&c);
  m->module_count = ussr_get_u16(&c);
  m->seed = ussr_get_u32(&c);
  m->time = ussr_get_u32(&c);
  m->family = ussr_get_u8(&c);
  m->connectors = ussr_get_u8(&c);
  m->joints = ussr_get_u8(&c);
  get_string(&c, &m->name_size, &m->name, 0, USSR_MAX_NAME);
  get_string(&c, &m->args_size, &m->args, 0, USSR_MAX_ARGS);
  s = done(&c);
  most = ussr_family_connectors(m->family);
  if (s == USSR_OK && m->connectors > (most ? most : USSR_MAX_CONNECTORS)) s = USSR_E_LIMIT;
  return s;
}

int8_t ussr_encode_refuse(UssrCursor* c, const UssrString* m) {
  uint16_t start = ussr_frame_begin(c, USSR_OP_REFUSE);
  put_string(c, m->size, m->text, 0, 0xff);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_refuse(const uint8_t* p, uint16_t n, UssrString* m) {
  UssrCursor c = reader(p, n);
  get_string(&c, &m->size, &m->text, 0, 0xff);
  return done(&c);
}

int8_t ussr_encode_bye(UssrCursor* c) { return ussr_frame_end(c, ussr_frame_begin(c, USSR_OP_BYE)); }

int8_t ussr_decode_bye(const uint8_t* p, uint16_t n) {
  (void)p;
  return n == 0 ? USSR_OK : USSR_E_LONG;
}

/* ---- turns: simulator to controller ------------------------------------------------------- */

int8_t ussr_encode_tick(UssrCursor* c, const UssrTick* m) {
  uint16_t start = ussr_frame_begin(c, USSR_OP_TICK);
  ussr_put_u32(c, m->time);
  ussr_put_u8(c, m->packets);
  put_string(c, m->sensor_size, m->sensors, 0, 0xff);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_tick(const uint8_t* p, uint16_t n, UssrTick* m) {
  UssrCursor c = reader(p, n);
  m->time = ussr_get_u32(&c);
  m->packets = ussr_get_u8(&c);
  get_string(&c, &m->sensor_size, &m->sensors, 0, 0xff);
  return done(&c);
}

int8_t ussr_encode_packet(UssrCursor* c, const UssrPacket* m) {
  uint16_t start = ussr_frame_begin(c, USSR_OP_PACKET);
  ussr_put_u8(c, m->channel);
  put_string(c, m->size, m->data, 0, USSR_MAX_PACKET);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_packet(const uint8_t* p, uint16_t n, UssrPacket* m) {
  UssrCursor c = reader(p, n);
  m->channel = ussr_get_u8(&c);
  get_string(&c, &m->size, &m->data, 0, USSR_MAX_PACKET);
  return done(&c);
}

/* ---- turns: controller to simulator ------------------------------------------------------- */

int8_t ussr_encode_sleep(UssrCursor* c, const UssrSleep* m) {
  uint16_t start = ussr_frame_begin(c, USSR_OP_SLEEP);
  ussr_put_u32(c, m->wake);
  ussr_put_u8(c, m->flags);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_sleep(const uint8_t* p, uint16_t n, UssrSleep* m) {
  UssrCursor c = reader(p, n);
  m->wake = ussr_get_u32(&c);
  m->flags = ussr_get_u8(&c);
  return done(&c);
}

int8_t ussr_encode_rotate_to(UssrCursor* c, const UssrRotateTo* m) {
  uint16_t start = ussr_frame_begin(c, USSR_OP_ROTATE_TO);
  ussr_put_u8(c, m->joint);
  ussr_put_f32(c, m->angle);
  ussr_put_i8(c, m->dir);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_rotate_to(const uint8_t* p, uint16_t n, UssrRotateTo* m) {
  UssrCursor c = reader(p, n);
  m->joint = ussr_get_u8(&c);
  m->angle = ussr_get_f32(&c);
  m->dir = ussr_get_i8(&c);
  return done(&c);
}

int8_t ussr_encode_rotate_continuous(UssrCursor* c, const UssrRotateContinuous* m) {
  uint16_t start = ussr_frame_begin(c, USSR_OP_ROTATE_CONTINUOUS);
  ussr_put_u8(c, m->joint);
  ussr_put_f32(c, m->speed);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_rotate_continuous(const uint8_t* p, uint16_t n, UssrRotateContinuous* m) {
  UssrCursor c = reader(p, n);
  m->joint = ussr_get_u8(&c);
  m->speed = ussr_get_f32(&c);
  return done(&c);
}

int8_t ussr_encode_u8(UssrCursor* c, UssrOpcode op, uint8_t v) {
  uint16_t start;
  if (op != USSR_OP_STOP && op != USSR_OP_CONNECT && op != USSR_OP_DISCONNECT && op != USSR_OP_SENSE)
    return USSR_E_OPCODE;
  start = ussr_frame_begin(c, op);
  ussr_put_u8(c, v);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_u8(const uint8_t* p, uint16_t n, uint8_t* v) {
  UssrCursor c = reader(p, n);
  *v = ussr_get_u8(&c);
  return done(&c);
}

int8_t ussr_encode_send(UssrCursor* c, const UssrPacket* m) {
  uint16_t start = ussr_frame_begin(c, USSR_OP_SEND);
  ussr_put_u8(c, m->channel);
  put_string(c, m->size, m->data, 1, USSR_MAX_PACKET);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_send(const uint8_t* p, uint16_t n, UssrPacket* m) {
  UssrCursor c = reader(p, n);
  m->channel = ussr_get_u8(&c);
  get_string(&c, &m->size, &m->data, 1, USSR_MAX_PACKET);
  return done(&c);
}

int8_t ussr_encode_log(UssrCursor* c, const UssrString* m) {
  uint16_t start = ussr_frame_begin(c, USSR_OP_LOG);
  put_string(c, m->size, m->text, 0, 0xff);
  return ussr_frame_end(c, start);
}

int8_t ussr_decode_log(const uint8_t* p, uint16_t n, UssrString* m) {
  UssrCursor c = reader(p, n);
  get_string(&c, &m->size, &m->text, 0, 0xff);
  return done(&c);
}

/* ---- any message -------------------------------------------------------------------------- */

int8_t ussr_decode_message(const uint8_t* frame, uint16_t length, UssrMessage* m) {
  const uint8_t* p = frame + 1;
  uint16_t n;
  if (length == 0) return USSR_E_FRAME;
  n = (uint16_t)(length - 1);
  m->op = frame[0];
  switch (m->op) {
    case USSR_OP_HELLO: return ussr_decode_hello(p, n, &m->u.hello);
    case USSR_OP_WELCOME: return ussr_decode_welcome(p, n, &m->u.welcome);
    case USSR_OP_REFUSE: return ussr_decode_refuse(p, n, &m->u.text);
    case USSR_OP_TICK: return ussr_decode_tick(p, n, &m->u.tick);
    case USSR_OP_PACKET: return ussr_decode_packet(p, n, &m->u.packet);
    case USSR_OP_SLEEP: return ussr_decode_sleep(p, n, &m->u.sleep);
    case USSR_OP_ROTATE_TO: return ussr_decode_rotate_to(p, n, &m->u.rotate_to);
    case USSR_OP_ROTATE_CONTINUOUS: return ussr_decode_rotate_continuous(p, n, &m->u.rotate_continuous);
    case USSR_OP_STOP:
    case USSR_OP_CONNECT:
    case USSR_OP_DISCONNECT:
    case USSR_OP_SENSE: return ussr_decode_u8(p, n, &m->u.value);
    case USSR_OP_SEND: return ussr_decode_send(p, n, &m->u.packet);
    case USSR_OP_LOG: return ussr_decode_log(p, n, &m->u.text);
    case USSR_OP_BYE: return ussr_decode_bye(p, n);
    default: return USSR_E_OPCODE;
  }
}

int8_t ussr_encode_message(UssrCursor* c, const UssrMessage* m) {
  switch (m->op) {
    case USSR_OP_HELLO: return ussr_encode_hello(c, &m->u.hello);
    case USSR_OP_WELCOME: return ussr_encode_welcome(c, &m->u.welcome);
    case USSR_OP_REFUSE: return ussr_encode_refuse(c, &m->u.text);
    case USSR_OP_TICK: return ussr_encode_tick(c, &m->u.tick);
    case USSR_OP_PACKET: return ussr_encode_packet(c, &m->u.packet);
    case USSR_OP_SLEEP: return ussr_encode_sleep(c, &m->u.sleep);
    case USSR_OP_ROTATE_TO: return ussr_encode_rotate_to(c, &m->u.rotate_to);
    case USSR_OP_ROTATE_CONTINUOUS: return ussr_encode_rotate_continuous(c, &m->u.rotate_continuous);
    case USSR_OP_STOP:
    case USSR_OP_CONNECT:
    case USSR_OP_DISCONNECT:
    case USSR_OP_SENSE: return ussr_encode_u8(c, (UssrOpcode)m->op, m->u.value);
    case USSR_OP_SEND: return ussr_encode_send(c, &m->u.packet);
    case USSR_OP_LOG: return ussr_encode_log(c, &m->u.text);
    case USSR_OP_BYE: return ussr_encode_bye(c);
    default: return USSR_E_OPCODE;
  }
}

/* ---- sensor blocks ------------------------------------------------------------------------ */

uint8_t ussr_sensor_bytes(uint8_t family) {
  return family == USSR_FAMILY_ATRON ? USSR_ATRON_SENSOR_BYTES : family == USSR_FAMILY_MTRAN ? USSR_MTRAN_SENSOR_BYTES : 0;
}

uint8_t ussr_family_connectors(uint8_t family) {
  return family == USSR_FAMILY_ATRON ? USSR_ATRON_CONNECTORS : family == USSR_FAMILY_MTRAN ? USSR_MTRAN_CONNECTORS : 0;
}

const char* ussr_family_name(uint8_t family) {
  return family == USSR_FAMILY_ATRON ? "ATRON" : family == USSR_FAMILY_MTRAN ? "M-TRAN" : "unknown family";
}

/* the fields of each block must add up to its size (C99 static assertions) */
typedef char ussr_atron_block_check[4 + 4 + 1 + USSR_CONNECTOR_SENSOR_BYTES == USSR_ATRON_SENSOR_BYTES ? 1 : -1];
typedef char ussr_largest_block_check[USSR_MTRAN_SENSOR_BYTES + USSR_MTRAN_CONNECTORS == USSR_MAX_SENSOR_BYTES &&
                                      USSR_ATRON_SENSOR_BYTES + USSR_ATRON_CONNECTORS <= USSR_MAX_SENSOR_BYTES ? 1 : -1];
typedef char ussr_mtran_block_check[4 * USSR_MTRAN_JOINTS * 2 + 1 + USSR_CONNECTOR_SENSOR_BYTES == USSR_MTRAN_SENSOR_BYTES ? 1 : -1];

int8_t ussr_check_sensors(uint8_t family, uint8_t connectors, uint8_t n) {
  uint8_t base = ussr_sensor_bytes(family);
  uint16_t full = (uint16_t)(base + connectors);
  if (!base || connectors > ussr_family_connectors(family)) return USSR_E_LIMIT;
  if (n == base || n == full) return USSR_OK;
  return n < full ? USSR_E_SHORT : USSR_E_LONG;
}

static void put_connectors(UssrCursor* c, const UssrConnectorSensors* s, uint8_t most) {
  uint8_t i;
  ussr_put_u8(c, s->connected);
  ussr_put_u8(c, s->latch);
  ussr_put_u8(c, s->nearby);
  for (i = 0; i < 3; ++i) ussr_put_i8(c, s->tilt[i]);
  if (s->proximity_count > most) {
    fail(c, USSR_E_LIMIT);
    return;
  }
  ussr_put_bytes(c, s->proximity, s->proximity_count);
}

/* the connector part; proximity bytes for each connector if the block is longer than its base */
static void get_connectors(UssrCursor* c, UssrConnectorSensors* s, uint8_t proximity) {
  uint8_t i;
  s->connected = ussr_get_u8(c);
  s->latch = ussr_get_u8(c);
  s->nearby = ussr_get_u8(c);
  for (i = 0; i < 3; ++i) s->tilt[i] = ussr_get_i8(c);
  s->proximity_count = proximity;
  for (i = 0; i < USSR_MAX_CONNECTORS; ++i) s->proximity[i] = i < proximity ? ussr_get_u8(c) : 0;
}

int8_t ussr_encode_atron_sensors(UssrCursor* c, const UssrAtronSensors* s) {
  ussr_put_f32(c, s->angle);
  ussr_put_f32(c, s->speed);
  ussr_put_u8(c, s->flags);
  put_connectors(c, &s->connectors, USSR_ATRON_CONNECTORS);
  return c->status;
}

int8_t ussr_decode_atron_sensors(const uint8_t* p, uint8_t n, uint8_t connectors, UssrAtronSensors* s) {
  /* the connector part checks the block's length */
  UssrCursor c = reader(p, n);
  int8_t st = ussr_decode_connector_sensors(p, n, USSR_FAMILY_ATRON, connectors, &s->connectors);
  if (st != USSR_OK) return st;
  s->angle = ussr_get_f32(&c);
  s->speed = ussr_get_f32(&c);
  s->flags = ussr_get_u8(&c);
  return USSR_OK;
}

int8_t ussr_encode_mtran_sensors(UssrCursor* c, const UssrMtranSensors* s) {
  uint8_t j;
  for (j = 0; j < USSR_MTRAN_JOINTS; ++j) ussr_put_f32(c, s->angle[j]);
  for (j = 0; j < USSR_MTRAN_JOINTS; ++j) ussr_put_f32(c, s->speed[j]);
  ussr_put_u8(c, s->flags);
  put_connectors(c, &s->connectors, USSR_MTRAN_CONNECTORS);
  return c->status;
}

int8_t ussr_decode_mtran_sensors(const uint8_t* p, uint8_t n, uint8_t connectors, UssrMtranSensors* s) {
  UssrCursor c = reader(p, n);
  uint8_t j;
  int8_t st = ussr_decode_connector_sensors(p, n, USSR_FAMILY_MTRAN, connectors, &s->connectors);
  if (st != USSR_OK) return st;
  for (j = 0; j < USSR_MTRAN_JOINTS; ++j) s->angle[j] = ussr_get_f32(&c);
  for (j = 0; j < USSR_MTRAN_JOINTS; ++j) s->speed[j] = ussr_get_f32(&c);
  s->flags = ussr_get_u8(&c);
  return USSR_OK;
}

int8_t ussr_decode_connector_sensors(const uint8_t* p, uint8_t n, uint8_t family, uint8_t connectors,
                                     UssrConnectorSensors* s) {
  uint8_t base = ussr_sensor_bytes(family);
  UssrCursor c = reader(p, n);
  int8_t st = ussr_check_sensors(family, connectors, n);
  if (st != USSR_OK) return st;
  c.pos = (uint16_t)(base - USSR_CONNECTOR_SENSOR_BYTES);
  get_connectors(&c, s, n > base ? connectors : 0);
  return done(&c);
}
