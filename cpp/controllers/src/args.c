/* SPDX-License-Identifier: MIT */
/* The controller argument string: "key=value key2=value2 flag", whitespace-separated, parsed
 * by hand (no stdio, no strtod). When a key repeats, the last one wins. */
#include <string.h>

#include "sdk.h"

static int is_space(char ch) { return ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r'; }

/* find the last token whose key is key: returns its value and sets *n, or NULL if absent
 * ("flag" alone has an empty value) */
static const char* find(const char* key, uint8_t* n) {
  const char* p = ussr_session.args;
  const char* found = 0;
  size_t k = key ? strlen(key) : 0;
  if (!k) return 0;
  while (*p) {
    const char *start, *end;
    while (is_space(*p)) ++p;
    start = p;
    while (*p && !is_space(*p)) ++p;
    end = p;
    if ((size_t)(end - start) >= k && !memcmp(start, key, k) && (start + k == end || start[k] == '=')) {
      found = start + k == end ? end : start + k + 1;
      *n = (uint8_t)(end - found);
    }
  }
  return found;
}

uint8_t ussr_arg_has(const char* key) {
  uint8_t n;
  return find(key, &n) ? 1 : 0;
}

uint8_t ussr_arg_is(const char* key, const char* value) {
  uint8_t n = 0;
  const char* v = find(key, &n);
  return v && value && strlen(value) == n && !memcmp(v, value, n);
}

int8_t ussr_arg_copy(const char* key, char* out, uint8_t size) {
  uint8_t n = 0;
  const char* v = find(key, &n);
  if (!v || !out) return USSR_E_ARG;
  if (n >= size) return USSR_E_SIZE;
  memcpy(out, v, n);
  out[n] = 0;
  return (int8_t)n;
}

/* [+-]digits, all of the n characters; returns 1 and sets *out, or 0 */
static int parse_int(const char* s, uint8_t n, int32_t* out) {
  uint32_t u = 0, limit;
  uint8_t i = 0, neg = 0;
  if (i < n && (s[i] == '-' || s[i] == '+')) neg = s[i++] == '-';
  if (i == n) return 0;
  limit = neg ? 2147483648u : 2147483647u;
  for (; i < n; ++i) {
    uint32_t d = (uint32_t)(s[i] - '0');
    if (s[i] < '0' || s[i] > '9' || u > (limit - d) / 10u) return 0;
    u = u * 10u + d;
  }
  *out = neg ? (int32_t)(0u - u) : (int32_t)u;
  return 1;
}

int32_t ussr_arg_int(const char* key, int32_t fallback) {
  uint8_t n = 0;
  int32_t v;
  const char* s = find(key, &n);
  return s && parse_int(s, n, &v) ? v : fallback;
}

/* 10^e for 0 <= e <= 38 by squaring (exact up to 10^10) */
static float pow10f_(int16_t e) {
  float r = 1.0f, p = 10.0f;
  while (e) {
    if (e & 1) r *= p;
    p *= p, e = (int16_t)(e >> 1);
  }
  return r;
}

/* [+-]digits[.digits][(e|E)[+-]digits], all of the n characters; returns 1 and sets *out, or 0 */
static int parse_float(const char* s, uint8_t n, float* out) {
  uint32_t mant = 0;
  int16_t exp10 = 0;
  uint8_t i = 0, neg = 0, digits = 0, point = 0;
  float v;
  if (i < n && (s[i] == '-' || s[i] == '+')) neg = s[i++] == '-';
  /* mantissa: keep 9 significant digits, count the rest in the exponent */
  for (; i < n; ++i) {
    if (s[i] == '.' && !point) {
      point = 1;
    } else if (s[i] >= '0' && s[i] <= '9') {
      ++digits;
      if (mant < 100000000u)
        mant = mant * 10u + (uint32_t)(s[i] - '0'), exp10 = (int16_t)(exp10 - point);
      else
        exp10 = (int16_t)(exp10 + !point);
    } else {
      break;
    }
  }
  if (!digits) return 0;
  /* exponent */
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    int32_t e;
    if (!parse_int(s + i + 1, (uint8_t)(n - i - 1), &e)) return 0;
    if (e > 100) e = 100;
    if (e < -100) e = -100;
    exp10 = (int16_t)(exp10 + e);
    i = n;
  }
  if (i != n) return 0;
  /* scale, staying inside the float range on the way */
  v = (float)mant;
  if (mant == 0) exp10 = 0;
  while (exp10 > 38) v *= 1e38f, exp10 = (int16_t)(exp10 - 38);
  while (exp10 < -38) v /= 1e38f, exp10 = (int16_t)(exp10 + 38);
  v = exp10 >= 0 ? v * pow10f_(exp10) : v / pow10f_((int16_t)-exp10);
  *out = neg ? -v : v;
  return 1;
}

float ussr_arg_float(const char* key, float fallback) {
  uint8_t n = 0;
  float v;
  const char* s = find(key, &n);
  return s && parse_float(s, n, &v) ? v : fallback;
}

uint8_t ussr_arg_floats(const char* key, float* out, uint8_t max) {
  uint8_t n = 0, count = 0, start = 0, i;
  const char* s = find(key, &n);
  if (!s) return 0;
  /* comma-separated values; the first malformed one ends the list */
  for (i = 0; i <= n && count < max; ++i) {
    if (i == n || s[i] == ',') {
      if (!parse_float(s + start, (uint8_t)(i - start), &out[count])) break;
      ++count;
      start = (uint8_t)(i + 1);
    }
  }
  return count;
}
