/* SPDX-License-Identifier: MIT */
/* Portable encode/decode of the wire protocol: explicit little-endian bytes, never a memcpy of a
 * struct, no malloc, no stdio. */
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
