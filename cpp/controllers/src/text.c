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

/* ten_to[k] = 10^k */
static const uint32_t ten_to[10] = {1u,      10u,      100u,      1000u,      10000u,
                                    100000u, 1000000u, 10000000u, 100000000u, 1000000000u};

/* the decimal digits of u, at least min_digits of them (zero-padded); by subtracting powers of
 * ten, as an 8-bit MCU has no divider (a 32-bit division costs about 600 cycles on an AVR) */
static void put_decimal(UssrText* t, uint32_t u, uint8_t min_digits) {
  uint8_t i, started = 0;
  for (i = 9; i > 0; --i) {
    char d = '0';
    while (u >= ten_to[i]) u -= ten_to[i], ++d;
    if (d != '0' || started || i < min_digits) put(t, d), started = 1;
  }
  put(t, (char)('0' + u));
}

void ussr_text_int(UssrText* t, int32_t v) {
  if (v < 0) put(t, '-');
  put_decimal(t, v < 0 ? 0u - (uint32_t)v : (uint32_t)v, 0);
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
  uint32_t scale, whole, frac;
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
  scale = ten_to[decimals];
  /* the whole part is exact; round the fraction and carry */
  whole = (uint32_t)v;
  frac = (uint32_t)((v - (float)whole) * (float)scale + 0.5f);
  if (frac >= scale) frac -= scale, ++whole;
  put_decimal(t, whole, 0);
  if (!decimals) return;
  put(t, '.');
  put_decimal(t, frac, decimals);
}
