/* SPDX-License-Identifier: MIT */
/* The paper's distributed learning rule (Christensen, Schultz, Stoy 2013, Algorithms 1 and 2):
 * one stateless learner chooses among a few actions (or gait-table set-points) and estimates each
 * one's reward by an exponential moving average. Portable C99: no malloc, no stdio, float only. */
#ifndef USSR_LEARNING_H
#define USSR_LEARNING_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- types ------------------------------------------------------------------------------- */

#define USSR_LEARN_MAX_ACTIONS 8 /* most actions or set-points a learner chooses among */

/** How a learner picks its next action. */
typedef enum {
  USSR_LEARN_NORMAL = 0,      /* Algorithm 1: epsilon-greedy */
  USSR_LEARN_ACCELERATED = 1, /* Algorithm 2: repeat the action while its reward beats every estimate */
  USSR_LEARN_RANDOM = 2       /* uniform random actions (1 - epsilon = 0), the paper's baseline */
} UssrLearnStrategy;

/** What an exploring pick (probability epsilon) draws from. */
typedef enum {
  USSR_LEARN_EXPLORE_ANY = 0,  /* any action, uniformly, the greedy one included (the paper's reading) */
  USSR_LEARN_EXPLORE_OTHER = 1 /* one of the other n - 1 actions: a non-greedy pick with probability epsilon */
} UssrLearnExplore;

/** A source of 32 random bits (the SDK's ussr_random_u32 on a module). */
typedef uint32_t (*UssrLearnRandom)(void);

/** One learner: Q estimates, parameters and where it is in its schedule. */
typedef struct {
  uint8_t n;                             /* number of actions */
  uint8_t strategy;                      /* UssrLearnStrategy */
  float alpha;                           /* smoothing factor of the moving average [-] */
  float epsilon;                         /* exploration probability [-] */
  uint8_t explore;                       /* UssrLearnExplore */
  float q[USSR_LEARN_MAX_ACTIONS];       /* reward estimates [reward units, m/s for velocity] */
  uint8_t order[USSR_LEARN_MAX_ACTIONS]; /* initialisation: the actions in their random order */
  uint8_t init_left;                     /* initialisation iterations still to come */
  uint8_t current;                       /* the action being executed */
  uint32_t iterations;                   /* rewards received */
} UssrLearner;

/* ---- the rule ---------------------------------------------------------------------------- */

/// Set up a learner over n actions (1..USSR_LEARN_MAX_ACTIONS) with the given strategy, alpha,
/// epsilon and explore (UssrLearnExplore); q0 gives the initial estimates (NULL: the paper's
/// initialisation phase, which tries every action once in random order and sets Q[A] to the reward
/// it got). Returns the first action.
uint8_t ussr_learn_init(UssrLearner* l, uint8_t n, uint8_t strategy, float alpha, float epsilon, uint8_t explore,
                        const float* q0, UssrLearnRandom rnd);
/// Take the reward of the action just executed (update its estimate: Q[A] = R during
/// initialisation, else Q[A] += alpha (R - Q[A])) and return the next action.
uint8_t ussr_learn_reward(UssrLearner* l, float reward, UssrLearnRandom rnd);
/// The action with the highest estimate (the lowest index among equals).
uint8_t ussr_learn_best(const UssrLearner* l);
/// A uniform random integer in [0, n) from rnd (n >= 1).
uint8_t ussr_learn_uniform(uint8_t n, UssrLearnRandom rnd);

/* ---- gait tables ------------------------------------------------------------------------- */

/// The gait-table row that applies elapsed [ms] into an iteration of period [ms] with rows rows
/// (rows evaluated cyclically, each for period / rows; rows - 1 after the period has ended).
uint8_t ussr_learn_row(uint32_t elapsed, uint32_t period, uint8_t rows);

#ifdef __cplusplus
}
#endif

#endif /* USSR_LEARNING_H */
