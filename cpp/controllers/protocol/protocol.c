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
    case USSR_OK:
      return "ok";
    case USSR_E_SPACE:
      return "the buffer is too small";
    case USSR_E_SHORT:
      return "the payload ends inside a field";
    case USSR_E_FRAME:
      return "the frame length is not in 1..192";
    case USSR_E_LONG:
      return "bytes are left after the last field";
    case USSR_E_LIMIT:
      return "a length or count is out of its range";
    case USSR_E_OPCODE:
      return "the opcode is unknown or not the expected one";
    case USSR_E_OTHER_VERSION:
      return "another protocol version";
    default:
      return "unknown status";
  }
}

/* the opcode table: each row of USSR_MESSAGES with the fixed bytes of its payload's fields */
#define FIXED_P(Type, member, FIELDS, doc) \
  FIXED_##member = USSR_X_FIXED(FIELDS), VARIABLE_##member = 0 FIELDS(NO_F, NO_A, IS_B, 0),
#define NO_F(T, kind, name, doc)
#define NO_A(T, kind, name, count, doc)
#define IS_B(T, size, name, max, doc) | 1
enum { USSR_PAYLOADS(FIXED_P, FIXED_P) FIXED_none = 0 };
#define INFO_M(NAME, name, op, direction, Type, member, check, doc) \
  {op, direction, FIXED_##member, VARIABLE_##member, #NAME},
#define INFO_E(NAME, name, op, direction, doc) {op, direction, 0, 0, #NAME},
static const UssrOpcodeInfo opcodes[] = {USSR_MESSAGES(INFO_M, INFO_E)};

const UssrOpcodeInfo* ussr_opcode_at(uint8_t i) { return i < sizeof opcodes / sizeof opcodes[0] ? &opcodes[i] : 0; }

const UssrOpcodeInfo* ussr_opcode_info(uint8_t op) {
  const UssrOpcodeInfo* e;
  uint8_t i;
  for (i = 0; (e = ussr_opcode_at(i)) != 0; ++i)
    if (e->op == op) return e;
  return 0;
}

/* ---- layouts: the field lists of protocol.h as bytes -------------------------------------------
 * Each payload and sensor block of protocol.h's tables becomes a list of entries, each a kind and
 * the offset of its member in the struct: 1..63 that many bytes of numbers (one, or an array),
 * little-endian; VERSION the u16 version that starts HELLO and WELCOME, checked first; STRING a u8
 * size then that many bytes, with the offsets of the size and pointer members and the size's
 * maximum. One reader and one writer walk the lists. On AVR the lists live in flash (PROGMEM). */

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define FIELDS const uint8_t PROGMEM
#define ROM(p) pgm_read_byte(p)
#else
#define FIELDS const uint8_t
#define ROM(p) (*(p))
#endif

#include <stddef.h>

enum { END = 0, VERSION = 64, STRING = 65 };
enum { W_U8 = 1, W_I8 = 1, W_U16 = 2, W_U32 = 4, W_F32 = 4, W_VERSION = VERSION };

/* A W member is copied byte for byte: every target of the SDK and the simulator (AVR, ARM
 * Cortex-M, x86-64, AArch64) stores integers and IEEE-754 floats little-endian, as the wire does,
 * so a member's bytes are its wire bytes and no shifts are needed (they cost flash on AVR). Only
 * single members (or arrays of them) are copied, never a struct: padding never reaches the wire.
 * A big-endian target would need the bytes reversed here, so the build refuses one;
 * tests/controllers/test_protocol.c checks the bytes of every message on the host. */
#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the wire codec copies little-endian members byte for byte: reverse them for a big-endian target"
#endif
#define AT(T, member) (uint8_t)offsetof(T, member)
#define LAYOUT_F(T, kind, name, doc) W_##kind, AT(T, name),
#define LAYOUT_A(T, kind, name, count, doc) W_##kind*(count), AT(T, name),
#define LAYOUT_B(T, size, name, max, doc) STRING, AT(T, size), AT(T, name), max,
/* a V payload is its one number: offset 0 */
#define LAYOUT_V(T, kind, name, doc) W_##kind, 0,
/* every struct's offsets fit a byte */
#define SMALL(T, what) typedef char what##_fits_a_byte[sizeof(T) < 256 ? 1 : -1];

#define PAYLOAD_P(Type, member, FIELDS_, doc)                                           \
  static FIELDS payload_##member[] = {FIELDS_(LAYOUT_F, LAYOUT_A, LAYOUT_B, Type) END}; \
  SMALL(Type, member)
#define PAYLOAD_V(ctype, member, FIELDS_, doc) \
  static FIELDS payload_##member[] = {FIELDS_(LAYOUT_V, LAYOUT_A, LAYOUT_B, 0) END};
USSR_PAYLOADS(PAYLOAD_P, PAYLOAD_V)
static FIELDS no_fields[] = {END};
#define BLOCK(NAME, name, Type, FIELDS_, label, doc)                                \
  static FIELDS block_##name[] = {FIELDS_(LAYOUT_F, LAYOUT_A, LAYOUT_B, Type) END}; \
  SMALL(Type, name)
USSR_FAMILIES(BLOCK)
static FIELDS block_connectors[] = {USSR_FIELDS_CONNECTORS(LAYOUT_F, LAYOUT_A, LAYOUT_B, UssrConnectorSensors) END};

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
      const uint8_t max = ROM(f + 3);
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
      if (*at > max)
        fail(c, USSR_E_LIMIT);
      else if (out)
        ussr_put_bytes(c, data, *at);
      else if (room(c, *at, USSR_E_SHORT))
        c->pos = (uint16_t)(c->pos + *at);
      f += 4;
    } else {
      /* a member's bytes are its wire bytes (see the byte order check above) */
      const uint8_t w = kind == VERSION ? 2 : kind;
      if (out)
        ussr_put_bytes(c, at, w);
      else
        ussr_get_bytes(c, at, w);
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

/* ---- messages ----------------------------------------------------------------------------------
 * The check column of USSR_MESSAGES names a rule beyond a message's field list: check_<check>,
 * given the message and the status of its fields (USSR_OK before encoding), returns the message's
 * status. check_none, the rule of most messages, is inlined away. */

static int8_t check_none(const void* m, int8_t status) {
  (void)m;
  return status;
}

/* WELCOME: a known family has at most its connectors, any family at most USSR_MAX_CONNECTORS */
static int8_t check_welcome(const void* p, int8_t status) {
  const UssrWelcome* m = (const UssrWelcome*)p;
  const uint8_t most = ussr_family_connectors(m->family);
  return status == USSR_OK && m->connectors > (most ? most : USSR_MAX_CONNECTORS) ? USSR_E_LIMIT : status;
}

/* SEND: at least one byte (a size of 0 was read unless the payload ended before it) */
static int8_t check_send(const void* p, int8_t status) {
  return status != USSR_E_SHORT && ((const UssrPacket*)p)->size == 0 ? USSR_E_LIMIT : status;
}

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

/* ussr_encode_<name> and ussr_decode_<name> of every row: nothing is written if the check fails */
#define CODEC_M(NAME, name, op, direction, Type, member, check, doc) \
  int8_t ussr_encode_##name(UssrCursor* c, const Type* m) {          \
    const int8_t s = check_##check(m, USSR_OK);                      \
    if (s == USSR_OK) return encode(c, op, payload_##member, m);     \
    fail(c, s);                                                      \
    return c->status;                                                \
  }                                                                  \
  int8_t ussr_decode_##name(const uint8_t* p, uint16_t n, Type* m) { \
    return check_##check(m, decode(payload_##member, p, n, m));      \
  }
#define CODEC_E(NAME, name, op, direction, doc)                                    \
  int8_t ussr_encode_##name(UssrCursor* c) { return encode(c, op, no_fields, 0); } \
  int8_t ussr_decode_##name(const uint8_t* p, uint16_t n) { return decode(no_fields, p, n, 0); }
USSR_MESSAGES(CODEC_M, CODEC_E)

int8_t ussr_encode_u8(UssrCursor* c, UssrOpcode op, uint8_t v) { return encode(c, op, payload_value, &v); }
int8_t ussr_decode_u8(const uint8_t* p, uint16_t n, uint8_t* v) { return decode(payload_value, p, n, v); }

/* ---- any message -------------------------------------------------------------------------- */

int8_t ussr_decode_message(const uint8_t* frame, uint16_t length, UssrMessage* m) {
  const uint8_t* p = frame + 1;
  uint16_t n;
  if (length == 0) return USSR_E_FRAME;
  n = (uint16_t)(length - 1);
  m->op = frame[0];
  switch (m->op) {
#define DECODE_M(NAME, name, op, direction, Type, member, check, doc) \
  case op:                                                            \
    return ussr_decode_##name(p, n, &m->u.member);
#define DECODE_E(NAME, name, op, direction, doc) \
  case op:                                       \
    return ussr_decode_##name(p, n);
    USSR_MESSAGES(DECODE_M, DECODE_E)
    default:
      return USSR_E_OPCODE;
  }
}

int8_t ussr_encode_message(UssrCursor* c, const UssrMessage* m) {
  switch (m->op) {
#define ENCODE_M(NAME, name, op, direction, Type, member, check, doc) \
  case op:                                                            \
    return ussr_encode_##name(c, &m->u.member);
#define ENCODE_E(NAME, name, op, direction, doc) \
  case op:                                       \
    return ussr_encode_##name(c);
    USSR_MESSAGES(ENCODE_M, ENCODE_E)
    default:
      return USSR_E_OPCODE;
  }
}

/* ---- sensor blocks ------------------------------------------------------------------------ */

uint8_t ussr_sensor_bytes(uint8_t family) {
#define SENSOR_BYTES(NAME, name, Type, FIELDS_, label, doc) \
  if (family == USSR_FAMILY_##NAME) return USSR_##NAME##_SENSOR_BYTES;
  USSR_FAMILIES(SENSOR_BYTES)
  return 0;
}

uint8_t ussr_family_connectors(uint8_t family) {
#define CONNECTORS(NAME, name, Type, FIELDS_, label, doc) \
  if (family == USSR_FAMILY_##NAME) return USSR_##NAME##_CONNECTORS;
  USSR_FAMILIES(CONNECTORS)
  return 0;
}

const char* ussr_family_name(uint8_t family) {
#define NAME_OF(NAME, name, Type, FIELDS_, label, doc) \
  if (family == USSR_FAMILY_##NAME) return label;
  USSR_FAMILIES(NAME_OF)
  return "unknown family";
}

/* every family's connectors fit the masks, and USSR_MAX_SENSOR_BYTES is the largest block */
#define FITS(NAME, name, Type, FIELDS_, label, doc)                                             \
  typedef char name##_connectors_fit[USSR_##NAME##_CONNECTORS <= USSR_MAX_CONNECTORS ? 1 : -1]; \
  typedef char                                                                                  \
      name##_block_fits[USSR_##NAME##_SENSOR_BYTES + USSR_##NAME##_CONNECTORS <= USSR_MAX_SENSOR_BYTES ? 1 : -1];
USSR_FAMILIES(FITS)

int8_t ussr_check_sensors(uint8_t family, uint8_t connectors, uint8_t n) {
  uint8_t base = ussr_sensor_bytes(family);
  uint16_t full = (uint16_t)(base + connectors);
  if (!base || connectors > ussr_family_connectors(family)) return USSR_E_LIMIT;
  if (n == base || n == full) return USSR_OK;
  return n < full ? USSR_E_SHORT : USSR_E_LONG;
}

/* a block: the family's fields f from m, then the connector part and its proximity (the hand-written
 * part of a block: its count is the module's connectors, and only a block that long has it) */
static int8_t encode_block(UssrCursor* c, const uint8_t* f, const void* m, const UssrConnectorSensors* k,
                           uint8_t family) {
  put_fields(c, f, m);
  put_fields(c, block_connectors, k);
  if (k->proximity_count > ussr_family_connectors(family))
    fail(c, USSR_E_LIMIT);
  else
    ussr_put_bytes(c, k->proximity, k->proximity_count);
  return c->status;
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
  get_fields(&c, block_connectors, s);
  s->proximity_count = n > base ? connectors : 0;
  ussr_get_bytes(&c, s->proximity, s->proximity_count);
  for (i = s->proximity_count; i < USSR_MAX_CONNECTORS; ++i) s->proximity[i] = 0;
  return c.status;
}

/* a block: the connector part (which checks the length), then the family's fields f */
static int8_t decode_block(const uint8_t* f, const uint8_t* p, uint8_t n, uint8_t family, uint8_t connectors, void* m,
                           UssrConnectorSensors* k) {
  UssrCursor c = ussr_cursor((uint8_t*)p, n);
  int8_t st = ussr_decode_connector_sensors(p, n, family, connectors, k);
  return st != USSR_OK ? st : get_fields(&c, f, m);
}

/* ussr_encode_<name>_sensors and ussr_decode_<name>_sensors of every family */
#define BLOCK_CODEC(NAME, name, Type, FIELDS_, label, doc)                                        \
  int8_t ussr_encode_##name##_sensors(UssrCursor* c, const Type* s) {                             \
    return encode_block(c, block_##name, s, &s->connectors, USSR_FAMILY_##NAME);                  \
  }                                                                                               \
  int8_t ussr_decode_##name##_sensors(const uint8_t* p, uint8_t n, uint8_t connectors, Type* s) { \
    return decode_block(block_##name, p, n, USSR_FAMILY_##NAME, connectors, s, &s->connectors);   \
  }
USSR_FAMILIES(BLOCK_CODEC)
