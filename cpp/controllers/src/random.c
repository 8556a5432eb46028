/* SPDX-License-Identifier: MIT */
/* Seeded random numbers: xorshift32 with a multiplicative output mix, 4 bytes of state.
 * The seed comes from WELCOME, so a run with the same seed repeats exactly. */
#include "sdk.h"

#define RNG_FALLBACK 0x6d2b79f5u /* any nonzero state */

/* a 32-bit avalanche of the seed, so nearby seeds give unrelated streams */
static uint32_t mix(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

void ussr_random_seed(uint32_t seed) {
  uint32_t s = mix(seed + 0x9e3779b9u);
  ussr_session.rng = s ? s : RNG_FALLBACK;
}

uint32_t ussr_random_u32(void) {
  uint32_t x = ussr_session.rng, r;
  if (!x) x = RNG_FALLBACK; /* before WELCOME */
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  ussr_session.rng = x;
  r = x * 0x9e3779bbu;
  return r ^ (r >> 16);
}

float ussr_random_float(void) {
  /* the top 24 bits: exactly representable, so the result stays below 1 */
  return (float)(ussr_random_u32() >> 8) * (1.0f / 16777216.0f);
}

uint32_t ussr_random_below(uint32_t n) {
  /* reject the low values that would make r % n uneven */
  uint32_t threshold, r;
  if (!n) return 0;
  threshold = (0u - n) % n;
  do r = ussr_random_u32();
  while (r < threshold);
  return r % n;
}
