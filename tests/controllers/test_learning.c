/* SPDX-License-Identifier: MIT */
/* The learning rule against hand-computed updates: Algorithm 1 and 2, epsilon-greedy with a
 * scripted random source, the initialisation phase, the acceleration condition, gait-table rows. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "ussr/learning.h"

static int failures = 0;
#define CHECK(cond) CHECK_INTO(failures, "CHECK", cond)
#define NEAR(a, b) (fabsf((a) - (b)) < 1e-6f)

/* a scripted random source: each value is a fraction in [0, 1) turned into 32 bits */
static float script[64];
static int pos = 0, len = 0;
static uint32_t scripted(void) {
  float f = pos < len ? script[pos++] : 0.0f;
  return (uint32_t)(f * 16777216.0f) << 8;
}
static void play(const float* v, int n) {
  int i;
  for (i = 0; i < n; ++i) script[i] = v[i];
  pos = 0, len = n;
}

static void test_normal_update_and_greedy_choice(void) {
  UssrLearner l;
  const float q0[3] = {0.1f, 0.0f, 0.0f};
  /* first choice: 0.9 >= epsilon 0.2, so greedy: action 0 (Q 0.1) */
  const float r1[] = {0.9f};
  play(r1, 1);
  CHECK(ussr_learn_init(&l, 3, USSR_LEARN_NORMAL, 0.1f, 0.2f, q0, scripted) == 0);
  /* reward 0.5: Q0 = 0.1 + 0.1 (0.5 - 0.1) = 0.14; greedy again (0.5 >= 0.2) */
  {
    const float r[] = {0.5f};
    play(r, 1);
    CHECK(ussr_learn_reward(&l, 0.5f, scripted) == 0);
    CHECK(NEAR(l.q[0], 0.14f) && NEAR(l.q[1], 0.0f) && NEAR(l.q[2], 0.0f));
  }
  /* explore: 0.1 < 0.2, then the uniform draw 0.7 picks action 2 (floor(0.7 * 3)) */
  {
    const float r[] = {0.1f, 0.7f};
    play(r, 2);
    CHECK(ussr_learn_reward(&l, 0.0f, scripted) == 2);
    CHECK(NEAR(l.q[0], 0.126f));  /* 0.14 + 0.1 (0 - 0.14) */
  }
  /* reward 1.0 for action 2: Q2 = 0.1; Algorithm 1 does not repeat it: greedy picks 0 (0.126) */
  {
    const float r[] = {0.9f};
    play(r, 1);
    CHECK(ussr_learn_reward(&l, 1.0f, scripted) == 0);
    CHECK(NEAR(l.q[2], 0.1f));
  }
  CHECK(l.iterations == 3);
}

static void test_accelerated_repeats_an_underestimated_action(void) {
  UssrLearner l;
  const float q0[3] = {0.1f, 0.0f, 0.0f};
  const float explore[] = {0.1f, 0.5f};  /* epsilon draw, then uniform 0.5 -> action 1 */
  play(explore, 2);
  CHECK(ussr_learn_init(&l, 3, USSR_LEARN_ACCELERATED, 0.1f, 0.2f, q0, scripted) == 1);
  /* reward 1.0 > max Q after the update (Q1 = 0.1, Q0 = 0.1): repeat action 1, no random draw */
  play(explore, 0);
  CHECK(ussr_learn_reward(&l, 1.0f, scripted) == 1);
  CHECK(NEAR(l.q[1], 0.1f) && pos == 0);
  /* again: Q1 = 0.1 + 0.1 (1 - 0.1) = 0.19 < 1: repeat */
  CHECK(ussr_learn_reward(&l, 1.0f, scripted) == 1);
  CHECK(NEAR(l.q[1], 0.19f));
  /* a reward below the best estimate: back to epsilon-greedy (0.9: greedy, action 1 with 0.181) */
  {
    const float r[] = {0.9f};
    play(r, 1);
    CHECK(ussr_learn_reward(&l, 0.1f, scripted) == 1);
    CHECK(NEAR(l.q[1], 0.181f));
  }
  /* a reward equal to the best estimate is not above it: no repeat */
  {
    UssrLearner m;
    const float q[2] = {0.5f, 0.5f}, g[] = {0.9f, 0.9f};
    play(g, 2);
    ussr_learn_init(&m, 2, USSR_LEARN_ACCELERATED, 0.0f, 0.2f, q, scripted);
    CHECK(ussr_learn_reward(&m, 0.5f, scripted) == 0 && pos == 2);
  }
}

static void test_initialisation_tries_every_action_once_in_random_order(void) {
  UssrLearner l;
  /* Fisher-Yates over (0 1 2): i=2 draws 0.0 -> j=0 gives (2 1 0); i=1 draws 0.9 -> j=1 keeps it */
  const float shuffle[] = {0.0f, 0.9f};
  play(shuffle, 2);
  CHECK(ussr_learn_init(&l, 3, USSR_LEARN_NORMAL, 0.1f, 0.2f, 0, scripted) == 2);
  CHECK(ussr_learn_reward(&l, 0.3f, scripted) == 1);  /* Q2 = 0.3 exactly, no moving average */
  CHECK(ussr_learn_reward(&l, 0.2f, scripted) == 0);
  {
    const float greedy[] = {0.5f};
    play(greedy, 1);
    CHECK(ussr_learn_reward(&l, 0.4f, scripted) == 0);  /* the last one: then greedy: Q0 = 0.4 is best */
  }
  CHECK(NEAR(l.q[0], 0.4f) && NEAR(l.q[1], 0.2f) && NEAR(l.q[2], 0.3f));
  CHECK(l.init_left == 0);
}

static void test_random_strategy_ignores_the_estimates(void) {
  UssrLearner l;
  const float q0[3] = {9.0f, 0.0f, 0.0f}, r[] = {0.99f, 0.4f};
  play(r, 2);
  CHECK(ussr_learn_init(&l, 3, USSR_LEARN_RANDOM, 0.1f, 0.0f, q0, scripted) == 2);  /* floor(0.99 * 3) */
  CHECK(ussr_learn_reward(&l, 0.0f, scripted) == 1);                                /* floor(0.4 * 3) */
}

static void test_uniform_covers_every_action(void) {
  const float r[] = {0.0f, 0.3f, 0.5f, 0.7f, 0.9f, 0.999f};
  int i, seen[5] = {0, 0, 0, 0, 0};
  play(r, 6);
  for (i = 0; i < 6; ++i) ++seen[ussr_learn_uniform(5, scripted)];
  CHECK(seen[0] == 1 && seen[1] == 1 && seen[2] == 1 && seen[3] == 1 && seen[4] == 2);
}

static void test_gait_table_rows(void) {
  /* 5 rows in 7000 ms: 1400 ms each, evaluated in turn; past the period the last row holds */
  CHECK(ussr_learn_row(0, 7000, 5) == 0);
  CHECK(ussr_learn_row(1399, 7000, 5) == 0);
  CHECK(ussr_learn_row(1400, 7000, 5) == 1);
  CHECK(ussr_learn_row(5600, 7000, 5) == 4);
  CHECK(ussr_learn_row(6999, 7000, 5) == 4);
  CHECK(ussr_learn_row(9000, 7000, 5) == 4);
  CHECK(ussr_learn_row(750, 1500, 5) == 2);  /* M-TRAN: 1.5 s iterations, 300 ms rows */
}

int main(void) {
  test_normal_update_and_greedy_choice();
  test_accelerated_repeats_an_underestimated_action();
  test_initialisation_tries_every_action_once_in_random_order();
  test_random_strategy_ignores_the_estimates();
  test_uniform_covers_every_action();
  test_gait_table_rows();
  if (failures) fprintf(stderr, "%d checks failed\n", failures);
  return failures ? 1 : 0;
}
