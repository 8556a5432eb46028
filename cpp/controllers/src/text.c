/* SPDX-License-Identifier: MIT */
/* Small text building by hand (no stdio): strings, decimal and hex integers, fixed-point floats. */
#include "ussr/ussr.h"

UssrText ussr_text(char* buf, uint8_t size) {
  UssrText t;
  t.buf = buf, t.size = size, t.len = 0;
  if (size) buf[0] = 0;
  return t;
}

/* append one character if it fits with its NUL */
static void put(UssrText* t, char ch) {
  if ((uint16_t)t->len + 1 >= t->size) return;
  t->buf[t->len++] = ch;
  t->buf[t->len] = 0;
}

void ussr_text_str(UssrText* t, const char* s) {
  if (!s) return;
  while (*s) put(t, *s++);
}

/* the decimal digits of u */
static void put_unsigned(UssrText* t, uint32_t u) {
  char digits[10];
  uint8_t n = 0;
  do digits[n++] = (char)('0' + u % 10u), u /= 10u;
  while (u);
  while (n) put(t, digits[--n]);
}

void ussr_text_int(UssrText* t, int32_t v) {
  if (v < 0) put(t, '-');
  put_unsigned(t, v < 0 ? 0u - (uint32_t)v : (uint32_t)v);
}

void ussr_text_hex(UssrText* t, uint32_t v, uint8_t digits) {
  static const char hex[] = "0123456789abcdef";
  int8_t i = 7;
  if (digits > 8) digits = 8;
  /* skip leading zeros beyond the minimum width */
  while (i > 0 && i >= digits && !((v >> (4 * i)) & 0xfu)) --i;
  for (; i >= 0; --i) put(t, hex[(v >> (4 * i)) & 0xfu]);
}

void ussr_text_float(UssrText* t, float v, uint8_t decimals) {
  uint32_t scale = 1, whole, frac;
  uint8_t i;
  if (v != v) {
    ussr_text_str(t, "nan");
    return;
  }
  if (v < 0.0f) put(t, '-'), v = -v;
  if (v >= 4294967040.0f) { /* the largest float below 2^32 */
    ussr_text_str(t, "inf");
    return;
  }
  if (decimals > 6) decimals = 6;
  for (i = 0; i < decimals; ++i) scale *= 10u;
  /* the whole part is exact; round the fraction and carry */
  whole = (uint32_t)v;
  frac = (uint32_t)((v - (float)whole) * (float)scale + 0.5f);
  if (frac >= scale) frac -= scale, ++whole;
  put_unsigned(t, whole);
  if (!decimals) return;
  put(t, '.');
  for (scale /= 10u; scale; scale /= 10u) put(t, (char)('0' + frac / scale % 10u));
}
