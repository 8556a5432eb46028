/* SPDX-License-Identifier: MIT */
/* The learning rule against hand-computed updates: Algorithm 1 and 2, epsilon-greedy with a
 * scripted random source, the initialisation phase, the acceleration condition, gait-table rows;
 * and the epsilon-greedy pick probabilities of both explore modes, counted over many picks. */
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
  CHECK(ussr_learn_init(&l, 3, USSR_LEARN_NORMAL, 0.1f, 0.2f, USSR_LEARN_EXPLORE_ANY, q0, scripted) == 0);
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
    CHECK(NEAR(l.q[0], 0.126f)); /* 0.14 + 0.1 (0 - 0.14) */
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
  const float explore[] = {0.1f, 0.5f}; /* epsilon draw, then uniform 0.5 -> action 1 */
  play(explore, 2);
  CHECK(ussr_learn_init(&l, 3, USSR_LEARN_ACCELERATED, 0.1f, 0.2f, USSR_LEARN_EXPLORE_ANY, q0, scripted) == 1);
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
    ussr_learn_init(&m, 2, USSR_LEARN_ACCELERATED, 0.0f, 0.2f, USSR_LEARN_EXPLORE_ANY, q, scripted);
    CHECK(ussr_learn_reward(&m, 0.5f, scripted) == 0 && pos == 2);
  }
}

static void test_initialisation_tries_every_action_once_in_random_order(void) {
  UssrLearner l;
  /* Fisher-Yates over (0 1 2): i=2 draws 0.0 -> j=0 gives (2 1 0); i=1 draws 0.9 -> j=1 keeps it */
  const float shuffle[] = {0.0f, 0.9f};
  play(shuffle, 2);
  CHECK(ussr_learn_init(&l, 3, USSR_LEARN_NORMAL, 0.1f, 0.2f, USSR_LEARN_EXPLORE_ANY, 0, scripted) == 2);
  CHECK(ussr_learn_reward(&l, 0.3f, scripted) == 1); /* Q2 = 0.3 exactly, no moving average */
  CHECK(ussr_learn_reward(&l, 0.2f, scripted) == 0);
  {
    const float greedy[] = {0.5f};
    play(greedy, 1);
    CHECK(ussr_learn_reward(&l, 0.4f, scripted) == 0); /* the last one: then greedy: Q0 = 0.4 is best */
  }
  CHECK(NEAR(l.q[0], 0.4f) && NEAR(l.q[1], 0.2f) && NEAR(l.q[2], 0.3f));
  CHECK(l.init_left == 0);
}

static void test_random_strategy_ignores_the_estimates(void) {
  UssrLearner l;
  const float q0[3] = {9.0f, 0.0f, 0.0f}, r[] = {0.99f, 0.4f};
  play(r, 2);
  /* floor(0.99 * 3) */
  CHECK(ussr_learn_init(&l, 3, USSR_LEARN_RANDOM, 0.1f, 0.0f, USSR_LEARN_EXPLORE_ANY, q0, scripted) == 2);
  CHECK(ussr_learn_reward(&l, 0.0f, scripted) == 1); /* floor(0.4 * 3) */
}

static void test_uniform_covers_every_action(void) {
  const float r[] = {0.0f, 0.3f, 0.5f, 0.7f, 0.9f, 0.999f};
  int i, seen[5] = {0, 0, 0, 0, 0};
  play(r, 6);
  for (i = 0; i < 6; ++i) ++seen[ussr_learn_uniform(5, scripted)];
  CHECK(seen[0] == 1 && seen[1] == 1 && seen[2] == 1 && seen[3] == 1 && seen[4] == 2);
}

/* a seeded xorshift32: the same stream on every machine, so the counts below are reproducible */
static uint32_t state = 2463534242u;
static uint32_t xorshift(void) {
  state ^= state << 13, state ^= state >> 17, state ^= state << 5;
  return state;
}

/* share of each action over many picks of a learner whose estimates never move (alpha 0) */
static void pick_shares(uint8_t n, uint8_t explore, float epsilon, const float* q0, double* share) {
  enum { PICKS = 100000 };
  UssrLearner l;
  long count[USSR_LEARN_MAX_ACTIONS] = {0};
  long i;
  state = 2463534242u;
  ussr_learn_init(&l, n, USSR_LEARN_NORMAL, 0.0f, epsilon, explore, q0, xorshift);
  for (i = 0; i < PICKS; ++i) ++count[ussr_learn_reward(&l, 0.0f, xorshift)];
  for (i = 0; i < n; ++i) share[i] = (double)count[i] / PICKS;
}

/* within 4.5 standard errors of p over 100000 picks: 0.004 at p = 0.1, while the two modes differ by 0.033 */
#define SHARE(s, p) (fabs((s) - (p)) < 4.5 * sqrt((p) * (1.0 - (p)) / 100000.0))

static void test_explore_any_may_pick_the_greedy_action(void) {
  /* greedy action 1 (the middle one, so the skip in explore=other is exercised on both sides) */
  const float q0[3] = {0.0f, 1.0f, 0.0f};
  double s[3];
  pick_shares(3, USSR_LEARN_EXPLORE_ANY, 0.2f, q0, s);
  /* 1 - epsilon + epsilon / 3 = 0.867 greedy; epsilon / 3 = 0.067 each other, 0.133 non-greedy */
  CHECK(SHARE(s[1], 0.8 + 0.2 / 3) && SHARE(s[0], 0.2 / 3) && SHARE(s[2], 0.2 / 3));
}

static void test_explore_other_never_redraws_the_greedy_action(void) {
  const float q0[3] = {0.0f, 1.0f, 0.0f}, q2[2] = {0.0f, 1.0f}, q5[5] = {0, 0, 0, 0, 1.0f};
  double s[5];
  pick_shares(3, USSR_LEARN_EXPLORE_OTHER, 0.2f, q0, s);
  /* greedy exactly 1 - epsilon = 0.8; the two others epsilon / 2 = 0.1 each */
  CHECK(SHARE(s[1], 0.8) && SHARE(s[0], 0.1) && SHARE(s[2], 0.1));
  pick_shares(2, USSR_LEARN_EXPLORE_OTHER, 0.2f, q2, s);
  CHECK(SHARE(s[0], 0.2) && SHARE(s[1], 0.8));
  /* a gait-table learner (5 set-points, 1 - epsilon = 0.96, Table 1), greedy the last one */
  pick_shares(5, USSR_LEARN_EXPLORE_OTHER, 0.04f, q5, s);
  CHECK(SHARE(s[4], 0.96) && SHARE(s[0], 0.01) && SHARE(s[3], 0.01));
  /* epsilon 1: never the greedy one */
  pick_shares(3, USSR_LEARN_EXPLORE_OTHER, 1.0f, q0, s);
  CHECK(s[1] == 0.0 && SHARE(s[0], 0.5) && SHARE(s[2], 0.5));
  /* a single action has no other: it is always picked */
  pick_shares(1, USSR_LEARN_EXPLORE_OTHER, 1.0f, q0, s);
  CHECK(s[0] == 1.0);
}

static void test_explore_other_with_a_scripted_draw(void) {
  UssrLearner l;
  const float q0[3] = {0.0f, 1.0f, 0.0f}, r[] = {0.1f, 0.4f, 0.1f, 0.7f};
  play(r, 4);
  /* 0.1 < epsilon: explore; floor(0.4 * 2) = 0 is below the greedy 1: action 0 */
  CHECK(ussr_learn_init(&l, 3, USSR_LEARN_NORMAL, 0.0f, 0.2f, USSR_LEARN_EXPLORE_OTHER, q0, scripted) == 0);
  /* floor(0.7 * 2) = 1 is at or past the greedy one: shifted to action 2 */
  CHECK(ussr_learn_reward(&l, 0.0f, scripted) == 2 && pos == 4);
}

static void test_random_strategy_is_uniform_in_either_explore_mode(void) {
  const float q0[3] = {0.0f, 1.0f, 0.0f};
  UssrLearner l;
  long count[3] = {0, 0, 0}, i;
  state = 2463534242u;
  ussr_learn_init(&l, 3, USSR_LEARN_RANDOM, 0.0f, 0.0f, USSR_LEARN_EXPLORE_OTHER, q0, xorshift);
  for (i = 0; i < 100000; ++i) ++count[ussr_learn_reward(&l, 0.0f, xorshift)];
  for (i = 0; i < 3; ++i) CHECK(SHARE(count[i] / 100000.0, 1.0 / 3));
}

static void test_gait_table_rows(void) {
  /* 5 rows in 7000 ms: 1400 ms each, evaluated in turn; past the period the last row holds */
  CHECK(ussr_learn_row(0, 7000, 5) == 0);
  CHECK(ussr_learn_row(1399, 7000, 5) == 0);
  CHECK(ussr_learn_row(1400, 7000, 5) == 1);
  CHECK(ussr_learn_row(5600, 7000, 5) == 4);
  CHECK(ussr_learn_row(6999, 7000, 5) == 4);
  CHECK(ussr_learn_row(9000, 7000, 5) == 4);
  CHECK(ussr_learn_row(750, 1500, 5) == 2); /* M-TRAN: 1.5 s iterations, 300 ms rows */
}

int main(void) {
  test_normal_update_and_greedy_choice();
  test_accelerated_repeats_an_underestimated_action();
  test_initialisation_tries_every_action_once_in_random_order();
  test_random_strategy_ignores_the_estimates();
  test_uniform_covers_every_action();
  test_explore_any_may_pick_the_greedy_action();
  test_explore_other_never_redraws_the_greedy_action();
  test_explore_other_with_a_scripted_draw();
  test_random_strategy_is_uniform_in_either_explore_mode();
  test_gait_table_rows();
  if (failures) fprintf(stderr, "%d checks failed\n", failures);
  return failures ? 1 : 0;
}
