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

/* no memcpy for 0 bytes: their pointer may be NULL (a HELLO without a token), undefined even then */
void ussr_put_bytes(UssrCursor* c, const uint8_t* p, uint16_t n) {
  if (!room(c, n, USSR_E_SPACE) || n == 0) return;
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
  if (!room(c, n, USSR_E_SHORT) || n == 0) return;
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

/* ---- field lists: every message's layout, once ------------------------------------------------
 * A message is a list of fields, each a kind and the offset of its member in the message's struct:
 * W1, W2, W4 an integer or float of that many bytes (little-endian; VERSION: the u16 version that
 * starts HELLO and WELCOME, checked first); STRING a u8 size then that many bytes, with the offsets
 * of the size and pointer members and the size's range. One reader and one writer walk the lists,
 * so a new field is one line here. On AVR the lists live in flash (PROGMEM), not in RAM. */

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define FIELDS const uint8_t PROGMEM
#define ROM(p) pgm_read_byte(p)
#else
#define FIELDS const uint8_t
#define ROM(p) (*(p))
#endif

#include <stddef.h>

enum { END = 0, W1 = 1, W2 = 2, W4 = 4, VERSION = 5, STRING = 6 };

/* A W member is copied byte for byte: every target of the SDK and the simulator (AVR, ARM
 * Cortex-M, x86-64, AArch64) stores integers and IEEE-754 floats little-endian, as the wire does,
 * so a member's bytes are its wire bytes and no shifts are needed (they cost flash on AVR). Only
 * single members are copied, never a struct: padding never reaches the wire. A big-endian target
 * would need the bytes reversed here, so the build refuses one; tests/controllers/test_protocol.c
 * checks the bytes of every message on the host. */
#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the wire codec copies little-endian members byte for byte: reverse them for a big-endian target"
#endif
#define AT(type, member) (uint8_t) offsetof(type, member)
#define STR(type, size, data, min, max) STRING, AT(type, size), AT(type, data), min, max

static FIELDS hello_fields[] = {VERSION, AT(UssrHello, version), W2, AT(UssrHello, module),
                                STR(UssrHello, token_size, token, 0, USSR_MAX_TOKEN), END};
static FIELDS welcome_fields[] = {VERSION, AT(UssrWelcome, version), W2, AT(UssrWelcome, module),
                                  W2, AT(UssrWelcome, module_count), W4, AT(UssrWelcome, seed),
                                  W4, AT(UssrWelcome, time), W1, AT(UssrWelcome, family),
                                  W1, AT(UssrWelcome, connectors), W1, AT(UssrWelcome, joints),
                                  STR(UssrWelcome, name_size, name, 0, USSR_MAX_NAME),
                                  STR(UssrWelcome, args_size, args, 0, USSR_MAX_ARGS), END};
static FIELDS string_fields[] = {STR(UssrString, size, text, 0, 0xff), END};
static FIELDS tick_fields[] = {W4, AT(UssrTick, time), W1, AT(UssrTick, packets),
                               STR(UssrTick, sensor_size, sensors, 0, 0xff), END};
static FIELDS packet_fields[] = {W1, AT(UssrPacket, channel), STR(UssrPacket, size, data, 0, USSR_MAX_PACKET), END};
static FIELDS send_fields[] = {W1, AT(UssrPacket, channel), STR(UssrPacket, size, data, 1, USSR_MAX_PACKET), END};
static FIELDS sleep_fields[] = {W4, AT(UssrSleep, wake), W1, AT(UssrSleep, flags), END};
static FIELDS rotate_to_fields[] = {W1, AT(UssrRotateTo, joint), W4, AT(UssrRotateTo, angle),
                                    W1, AT(UssrRotateTo, dir), END};
static FIELDS rotate_continuous_fields[] = {W1, AT(UssrRotateContinuous, joint), W4, AT(UssrRotateContinuous, speed), END};
static FIELDS u8_fields[] = {W1, 0, END};
static FIELDS no_fields[] = {END};
static FIELDS atron_fields[] = {W4, AT(UssrAtronSensors, angle), W4, AT(UssrAtronSensors, speed),
                                W1, AT(UssrAtronSensors, flags), END};
static FIELDS mtran_fields[] = {W4, AT(UssrMtranSensors, angle[0]), W4, AT(UssrMtranSensors, angle[1]),
                                W4, AT(UssrMtranSensors, speed[0]), W4, AT(UssrMtranSensors, speed[1]),
                                W1, AT(UssrMtranSensors, flags), END};
static FIELDS connector_fields[] = {W1, AT(UssrConnectorSensors, connected), W1, AT(UssrConnectorSensors, latch),
                                    W1, AT(UssrConnectorSensors, nearby), W1, AT(UssrConnectorSensors, tilt[0]),
                                    W1, AT(UssrConnectorSensors, tilt[1]), W1, AT(UssrConnectorSensors, tilt[2]), END};

/* mark the cursor with an error unless it has one */
static void fail(UssrCursor* c, int8_t status) {
  if (c->status == USSR_OK) c->status = status;
}

/* walk field list f over the struct at m: append its fields to c (out = 1; m is only read), or read
 * them from c (out = 0), stopping at the first error (the fields read before it keep their values);
 * returns the cursor's status, or USSR_E_OTHER_VERSION after a version that is not ours. One walker
 * for both ways keeps the codec small on AVR. */
static int8_t walk(UssrCursor* c, const uint8_t* f, void* m, uint8_t out) {
  uint8_t* b = (uint8_t*)m;
  uint8_t kind;
  while ((kind = ROM(f)) != END && c->status == USSR_OK) {
    uint8_t* at = b + ROM(f + 1);
    if (kind == STRING) {
      const uint8_t min = ROM(f + 3), max = ROM(f + 4);
      uint8_t* ptr = b + ROM(f + 2);
      const uint8_t* data;
      if (out) {
        memcpy(&data, ptr, sizeof data);
        ussr_put_u8(c, *at);
      } else {
        *at = ussr_get_u8(c);
        data = c->data + c->pos;
        memcpy(ptr, &data, sizeof data);
      }
      /* the size in its range, then its bytes: copied out, or skipped (they stay in the payload) */
      if (c->status != USSR_OK) break;
      if (*at < min || *at > max) fail(c, USSR_E_LIMIT);
      else if (out) ussr_put_bytes(c, data, *at);
      else if (room(c, *at, USSR_E_SHORT)) c->pos = (uint16_t)(c->pos + *at);
      f += 5;
    } else {
      /* a member's bytes are its wire bytes (see the byte order check above) */
      const uint8_t w = kind == VERSION ? 2 : kind;
      if (out) ussr_put_bytes(c, at, w);
      else ussr_get_bytes(c, at, w);
      /* another version may lay out the rest differently: stop after its version */
      if (kind == VERSION && c->status == USSR_OK && (at[0] | at[1] << 8) != USSR_PROTOCOL_VERSION)
        return USSR_E_OTHER_VERSION;
      f += 2;
    }
  }
  return c->status;
}

/* append the fields of list f from the struct at m */
static void put_fields(UssrCursor* c, const uint8_t* f, const void* m) { walk(c, f, (void*)m, 1); }

/* read the fields of list f into the struct at m */
static int8_t get_fields(UssrCursor* c, const uint8_t* f, void* m) { return walk(c, f, m, 0); }

/* a whole frame: opcode, then the fields */
static int8_t encode(UssrCursor* c, uint8_t op, const uint8_t* f, const void* m) {
  uint16_t start = ussr_frame_begin(c, (UssrOpcode)op);
  put_fields(c, f, m);
  return ussr_frame_end(c, start);
}

/* a whole payload: the fields, then nothing (USSR_E_LONG if bytes are left) */
static int8_t decode(const uint8_t* f, const uint8_t* p, uint16_t n, void* m) {
  UssrCursor c = ussr_cursor((uint8_t*)p, n); /* the get functions never write through it */
  int8_t s = get_fields(&c, f, m);
  if (s != USSR_OK) return s;
  return c.pos == c.size ? USSR_OK : USSR_E_LONG;
}

/* ---- messages ----------------------------------------------------------------------------- */

int8_t ussr_encode_hello(UssrCursor* c, const UssrHello* m) { return encode(c, USSR_OP_HELLO, hello_fields, m); }
int8_t ussr_decode_hello(const uint8_t* p, uint16_t n, UssrHello* m) { return decode(hello_fields, p, n, m); }

/* a known family has at most its connectors, any family at most USSR_MAX_CONNECTORS */
static uint8_t connectors_fit(const UssrWelcome* m) {
  uint8_t most = ussr_family_connectors(m->family);
  return m->connectors <= (most ? most : USSR_MAX_CONNECTORS);
}

int8_t ussr_encode_welcome(UssrCursor* c, const UssrWelcome* m) {
  if (!connectors_fit(m)) fail(c, USSR_E_LIMIT);
  return encode(c, USSR_OP_WELCOME, welcome_fields, m);
}

int8_t ussr_decode_welcome(const uint8_t* p, uint16_t n, UssrWelcome* m) {
  int8_t s = decode(welcome_fields, p, n, m);
  return s == USSR_OK && !connectors_fit(m) ? USSR_E_LIMIT : s;
}

int8_t ussr_encode_refuse(UssrCursor* c, const UssrString* m) { return encode(c, USSR_OP_REFUSE, string_fields, m); }
int8_t ussr_decode_refuse(const uint8_t* p, uint16_t n, UssrString* m) { return decode(string_fields, p, n, m); }
int8_t ussr_encode_tick(UssrCursor* c, const UssrTick* m) { return encode(c, USSR_OP_TICK, tick_fields, m); }
int8_t ussr_decode_tick(const uint8_t* p, uint16_t n, UssrTick* m) { return decode(tick_fields, p, n, m); }
int8_t ussr_encode_packet(UssrCursor* c, const UssrPacket* m) { return encode(c, USSR_OP_PACKET, packet_fields, m); }
int8_t ussr_decode_packet(const uint8_t* p, uint16_t n, UssrPacket* m) { return decode(packet_fields, p, n, m); }
int8_t ussr_encode_sleep(UssrCursor* c, const UssrSleep* m) { return encode(c, USSR_OP_SLEEP, sleep_fields, m); }
int8_t ussr_decode_sleep(const uint8_t* p, uint16_t n, UssrSleep* m) { return decode(sleep_fields, p, n, m); }

int8_t ussr_encode_rotate_to(UssrCursor* c, const UssrRotateTo* m) {
  return encode(c, USSR_OP_ROTATE_TO, rotate_to_fields, m);
}
int8_t ussr_decode_rotate_to(const uint8_t* p, uint16_t n, UssrRotateTo* m) {
  return decode(rotate_to_fields, p, n, m);
}
int8_t ussr_encode_rotate_continuous(UssrCursor* c, const UssrRotateContinuous* m) {
  return encode(c, USSR_OP_ROTATE_CONTINUOUS, rotate_continuous_fields, m);
}
int8_t ussr_decode_rotate_continuous(const uint8_t* p, uint16_t n, UssrRotateContinuous* m) {
  return decode(rotate_continuous_fields, p, n, m);
}

int8_t ussr_encode_u8(UssrCursor* c, UssrOpcode op, uint8_t v) { return encode(c, op, u8_fields, &v); }
int8_t ussr_decode_u8(const uint8_t* p, uint16_t n, uint8_t* v) { return decode(u8_fields, p, n, v); }

int8_t ussr_encode_send(UssrCursor* c, const UssrPacket* m) { return encode(c, USSR_OP_SEND, send_fields, m); }
int8_t ussr_decode_send(const uint8_t* p, uint16_t n, UssrPacket* m) { return decode(send_fields, p, n, m); }
int8_t ussr_encode_log(UssrCursor* c, const UssrString* m) { return encode(c, USSR_OP_LOG, string_fields, m); }
int8_t ussr_decode_log(const uint8_t* p, uint16_t n, UssrString* m) { return decode(string_fields, p, n, m); }
int8_t ussr_encode_bye(UssrCursor* c) { return encode(c, USSR_OP_BYE, no_fields, 0); }
int8_t ussr_decode_bye(const uint8_t* p, uint16_t n) { return decode(no_fields, p, n, 0); }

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
typedef char ussr_mtran_block_check[4 * USSR_MTRAN_JOINTS * 2 + 1 + USSR_CONNECTOR_SENSOR_BYTES == USSR_MTRAN_SENSOR_BYTES ? 1 : -1];
typedef char ussr_largest_block_check[USSR_MTRAN_SENSOR_BYTES + USSR_MTRAN_CONNECTORS == USSR_MAX_SENSOR_BYTES &&
                                      USSR_ATRON_SENSOR_BYTES + USSR_ATRON_CONNECTORS <= USSR_MAX_SENSOR_BYTES ? 1 : -1];

int8_t ussr_check_sensors(uint8_t family, uint8_t connectors, uint8_t n) {
  uint8_t base = ussr_sensor_bytes(family);
  uint16_t full = (uint16_t)(base + connectors);
  if (!base || connectors > ussr_family_connectors(family)) return USSR_E_LIMIT;
  if (n == base || n == full) return USSR_OK;
  return n < full ? USSR_E_SHORT : USSR_E_LONG;
}

/* a block: the family's joint fields f from m, then the connector part */
static int8_t encode_block(UssrCursor* c, const uint8_t* f, const void* m, const UssrConnectorSensors* k, uint8_t family) {
  put_fields(c, f, m);
  put_fields(c, connector_fields, k);
  if (k->proximity_count > ussr_family_connectors(family)) fail(c, USSR_E_LIMIT);
  else ussr_put_bytes(c, k->proximity, k->proximity_count);
  return c->status;
}

int8_t ussr_encode_atron_sensors(UssrCursor* c, const UssrAtronSensors* s) {
  return encode_block(c, atron_fields, s, &s->connectors, USSR_FAMILY_ATRON);
}

int8_t ussr_encode_mtran_sensors(UssrCursor* c, const UssrMtranSensors* s) {
  return encode_block(c, mtran_fields, s, &s->connectors, USSR_FAMILY_MTRAN);
}

int8_t ussr_decode_connector_sensors(const uint8_t* p, uint8_t n, uint8_t family, uint8_t connectors,
                                     UssrConnectorSensors* s) {
  int8_t st = ussr_check_sensors(family, connectors, n);
  uint8_t i, base = ussr_sensor_bytes(family);
  UssrCursor c;
  if (st != USSR_OK) return st;
  /* the connector part ends the block's base; proximity bytes follow if the block is longer */
  c = ussr_cursor((uint8_t*)p, n);
  c.pos = (uint16_t)(base - USSR_CONNECTOR_SENSOR_BYTES);
  get_fields(&c, connector_fields, s);
  s->proximity_count = n > base ? connectors : 0;
  ussr_get_bytes(&c, s->proximity, s->proximity_count);
  for (i = s->proximity_count; i < USSR_MAX_CONNECTORS; ++i) s->proximity[i] = 0;
  return c.status;
}

/* a block: the connector part (which checks the length), then the family's joint fields f */
static int8_t decode_block(const uint8_t* f, const uint8_t* p, uint8_t n, uint8_t family, uint8_t connectors, void* m,
                           UssrConnectorSensors* k) {
  UssrCursor c = ussr_cursor((uint8_t*)p, n);
  int8_t st = ussr_decode_connector_sensors(p, n, family, connectors, k);
  return st != USSR_OK ? st : get_fields(&c, f, m);
}

int8_t ussr_decode_atron_sensors(const uint8_t* p, uint8_t n, uint8_t connectors, UssrAtronSensors* s) {
  return decode_block(atron_fields, p, n, USSR_FAMILY_ATRON, connectors, s, &s->connectors);
}

int8_t ussr_decode_mtran_sensors(const uint8_t* p, uint8_t n, uint8_t connectors, UssrMtranSensors* s) {
  return decode_block(mtran_fields, p, n, USSR_FAMILY_MTRAN, connectors, s, &s->connectors);
}
