/* SPDX-License-Identifier: MIT */
/* Self-reconfiguration by a script that every module of the robot holds: a list of steps, each done by
 * one module (open a latch, close a latch, turn the centre joint), in order. A distributed step counter
 * sequences them: the module that finishes step k sends "step k+1" over IR to its neighbours, and every
 * module passes a newer step on, so the next module learns its turn however far away it is (USSR's
 * token-passing EightToCar controller, as a reusable helper). ATRON only.
 *
 * Script: steps separated by commas, each MODULE OP ARG with MODULE the module index
 * (ussr_module_id), OP 'o' (open the latch of male connector ARG), 'c' (close it), 't' (turn the
 * centre joint to ARG degrees, the shortest way) or 'r' (turn it on by a quarter, ARG 1 positive or
 * -1 negative, as USSR's rotate(dir)). Example, the crawler into the quadruped:
 * "0o4,7o4,7o6,1t-90". The message handler passes messages to ussr_reconf_handle; the main loop calls
 * ussr_reconf_poll until it returns USSR_RECONF_DONE or USSR_RECONF_FAILED. */
#ifndef USSR_RECONFIG_H
#define USSR_RECONFIG_H

#include <stdint.h>

#include "ussr.h"

#ifdef __cplusplus
extern "C" {
#endif

#define USSR_RECONF_MAX_STEPS 32
#define USSR_RECONF_MESSAGE 'K'             /* the step counter: 'K' u8 step */
#define USSR_RECONF_SETTLE_MS 4000u         /* after the start, before step 0: every joint is home by then */
#define USSR_RECONF_STEP_TIMEOUT_MS 120000u /* a step not done by then fails the reconfiguration */

/* what ussr_reconf_poll returns */
enum { USSR_RECONF_IDLE = 0, USSR_RECONF_RUNNING = 1, USSR_RECONF_DONE = 2, USSR_RECONF_FAILED = 3 };

typedef struct {
  uint8_t module; /* who does it (ussr_module_id) */
  char op;        /* 'o' open latch, 'c' close latch, 't' turn to, 'r' a quarter turn */
  int16_t arg;    /* connector, or the angle [degrees] */
} UssrReconfStep;

typedef struct {
  UssrReconfStep steps[USSR_RECONF_MAX_STEPS];
  uint8_t n;    /* number of steps */
  uint8_t step; /* the step the robot is at, as far as this module knows (n: all done) */
  uint8_t started, acting, forward, failed;
  uint8_t from;   /* the channel the newest step came in on (not sent back there); 255: none */
  uint32_t since; /* when the start came or the current action began [ms] */
} UssrReconf;

/// Load a script into r (not started); returns the number of steps, or USSR_E_ARG (nothing loaded)
/// if it is malformed, has more than USSR_RECONF_MAX_STEPS steps or names an odd connector.
int8_t ussr_reconf_load(UssrReconf* r, const char* script);
/// Start at step 0 now: every module is to start at the same time (a radio message, a shared time).
void ussr_reconf_start(UssrReconf* r);
/// From the message handler: take a step-counter message; returns 1 if it was one, else 0.
uint8_t ussr_reconf_handle(UssrReconf* r, uint8_t channel, const uint8_t* data, uint8_t size);
/// From the main loop: do this module's step when it is due, pass newer steps on; returns
/// USSR_RECONF_*; *wake is lowered to when it wants to be called again [ms, ussr_time_ms].
uint8_t ussr_reconf_poll(UssrReconf* r, uint32_t* wake);

#ifdef __cplusplus
}
#endif

#endif /* USSR_RECONFIG_H */
