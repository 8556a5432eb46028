/* SPDX-License-Identifier: MIT */
#include "ussr/learning.h"

uint8_t ussr_learn_uniform(uint8_t n, UssrLearnRandom rnd) {
  /* the top 24 bits as a fraction, times n: unbiased enough for n <= 8 (error below 1e-6) */
  uint32_t r = rnd() >> 8;
  return (uint8_t)(((uint64_t)r * n) >> 24);
}

static float unit(UssrLearnRandom rnd) { return (float)(rnd() >> 8) * (1.0f / 16777216.0f); }

uint8_t ussr_learn_best(const UssrLearner* l) {
  uint8_t i, best = 0;
  for (i = 1; i < l->n; ++i)
    if (l->q[i] > l->q[best]) best = i;
  return best;
}

static float max_q(const UssrLearner* l) { return l->q[ussr_learn_best(l)]; }

/* epsilon-greedy: the best estimate with probability 1 - epsilon, else a random action: any of the
 * n (the greedy one included, so a non-greedy pick has probability epsilon (n - 1) / n), or with
 * USSR_LEARN_EXPLORE_OTHER one of the other n - 1. The random strategy is uniform over all n. */
static uint8_t select_action(const UssrLearner* l, UssrLearnRandom rnd) {
  uint8_t best, a;
  if (l->strategy == USSR_LEARN_RANDOM) return ussr_learn_uniform(l->n, rnd);
  if (!(unit(rnd) < l->epsilon)) return ussr_learn_best(l);
  if (l->explore != USSR_LEARN_EXPLORE_OTHER || l->n < 2) return ussr_learn_uniform(l->n, rnd);
  best = ussr_learn_best(l);
  a = ussr_learn_uniform((uint8_t)(l->n - 1), rnd);
  return a >= best ? (uint8_t)(a + 1) : a; /* skip over the greedy action */
}

uint8_t ussr_learn_init(UssrLearner* l, uint8_t n, uint8_t strategy, float alpha, float epsilon, uint8_t explore,
                        const float* q0, UssrLearnRandom rnd) {
  uint8_t i;
  if (n < 1) n = 1;
  if (n > USSR_LEARN_MAX_ACTIONS) n = USSR_LEARN_MAX_ACTIONS;
  l->n = n, l->strategy = strategy, l->alpha = alpha, l->epsilon = epsilon, l->iterations = 0;
  l->explore = explore;
  for (i = 0; i < n; ++i) l->q[i] = q0 ? q0[i] : 0.0f, l->order[i] = i;
  if (q0) {
    l->init_left = 0;
    l->current = select_action(l, rnd);
    return l->current;
  }
  /* initialisation phase: every action once, in a random order (Fisher-Yates) */
  for (i = (uint8_t)(n - 1); i > 0; --i) {
    uint8_t j = ussr_learn_uniform((uint8_t)(i + 1), rnd), t = l->order[i];
    l->order[i] = l->order[j], l->order[j] = t;
  }
  l->init_left = n;
  l->current = l->order[0];
  return l->current;
}

uint8_t ussr_learn_reward(UssrLearner* l, float reward, UssrLearnRandom rnd) {
  ++l->iterations;
  if (l->init_left > 0) {
    l->q[l->current] = reward;
    --l->init_left;
    if (l->init_left > 0) return l->current = l->order[l->n - l->init_left];
  } else {
    l->q[l->current] += l->alpha * (reward - l->q[l->current]);
  }
  /* Algorithm 2: a reward above every estimate means the action may be underestimated: repeat it */
  if (l->strategy == USSR_LEARN_ACCELERATED && max_q(l) < reward) return l->current;
  return l->current = select_action(l, rnd);
}

uint8_t ussr_learn_row(uint32_t elapsed, uint32_t period, uint8_t rows) {
  uint32_t row;
  if (rows == 0 || period == 0) return 0;
  row = (uint32_t)(((uint64_t)elapsed * rows) / period);
  return (uint8_t)(row >= rows ? rows - 1u : row);
}
