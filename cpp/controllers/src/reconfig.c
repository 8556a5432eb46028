/* SPDX-License-Identifier: MIT */
/* Scripted self-reconfiguration with a distributed step counter (reconfig.h). */
#include "ussr/reconfig.h"

#include "ussr/atron.h"

/* a command's effect shows in the getters only from the next tick: judge a step after this long */
#define SEEN_MS 100u
#define POLL_MS 50u

static uint8_t is_digit(char c) { return c >= '0' && c <= '9'; }

/* a decimal number with an optional '-' at *s; advances *s; 0 if there are no digits */
static uint8_t parse_int(const char** s, int32_t* out) {
  int32_t v = 0, sign = 1;
  uint8_t digits = 0;
  if (**s == '-') sign = -1, ++*s;
  while (is_digit(**s) && digits < 6) v = v * 10 + (**s - '0'), ++*s, ++digits;
  *out = sign * v;
  return (uint8_t)(digits > 0 && !is_digit(**s));
}

int8_t ussr_reconf_load(UssrReconf* r, const char* script) {
  UssrReconf fresh = {{{0, 0, 0}}, 0, 0, 0, 0, 0, 0, 255, 0};
  const char* s = script;
  if (!s || !*s) return USSR_E_ARG;
  while (*s) {
    int32_t module, arg;
    char op;
    if (fresh.n == USSR_RECONF_MAX_STEPS || !parse_int(&s, &module) || module < 0 || module > 255) return USSR_E_ARG;
    op = *s++;
    if ((op != 'o' && op != 'c' && op != 't' && op != 'r') || !parse_int(&s, &arg)) return USSR_E_ARG;
    if (op == 'r' && arg != 1 && arg != -1) return USSR_E_ARG;
    if ((op == 'o' || op == 'c') && (arg < 0 || arg >= ATRON_CONNECTORS || arg % 2))
      return USSR_E_ARG; /* a male connector */
    if (op == 't' && (arg <= -360 || arg >= 360)) return USSR_E_ARG;
    fresh.steps[fresh.n].module = (uint8_t)module, fresh.steps[fresh.n].op = op;
    fresh.steps[fresh.n].arg = (int16_t)arg, ++fresh.n;
    if (*s == ',') {
      ++s;
      if (!*s) return USSR_E_ARG; /* a trailing comma */
    } else if (*s) {
      return USSR_E_ARG;
    }
  }
  *r = fresh;
  return (int8_t)r->n;
}

void ussr_reconf_start(UssrReconf* r) {
  if (r->started) return;
  r->started = 1, r->step = 0, r->acting = 0, r->since = ussr_time_ms();
}

uint8_t ussr_reconf_handle(UssrReconf* r, uint8_t channel, const uint8_t* data, uint8_t size) {
  if (size != 2 || data[0] != USSR_RECONF_MESSAGE) return 0;
  /* a newer step starts the reconfiguration here too (a module the start did not reach) */
  if (data[1] > r->step && data[1] <= r->n) {
    if (!r->started) r->started = 1, r->since = ussr_time_ms();
    r->step = data[1], r->acting = 0, r->from = channel, r->forward = 1;
    ussr_wake();
  }
  return 1;
}

/* tell the neighbours (all but the one the step came from) the step we are at */
static void pass_on(UssrReconf* r) {
  uint8_t msg[2], c;
  msg[0] = USSR_RECONF_MESSAGE, msg[1] = r->step;
  for (c = 0; c < ATRON_CONNECTORS; ++c)
    if (c != r->from && atron_is_nearby(c)) ussr_send(c, msg, sizeof msg);
  r->forward = 0;
}

static uint8_t step_done(const UssrReconfStep* s) {
  uint8_t c = (uint8_t)s->arg;
  if (s->op == 'o') return (uint8_t)(!atron_is_connected(c) && !atron_is_latch_busy(c));
  if (s->op == 'c') return (uint8_t)(atron_is_connected(c) && !atron_is_latch_busy(c));
  return (uint8_t)!atron_is_rotating();
}

uint8_t ussr_reconf_poll(UssrReconf* r, uint32_t* wake) {
  uint32_t now = ussr_time_ms();
  const UssrReconfStep* s;
  if (r->failed) return USSR_RECONF_FAILED;
  if (!r->started) return USSR_RECONF_IDLE;
  if (r->forward) pass_on(r);
  if (r->step >= r->n) return USSR_RECONF_DONE;
  if (now + POLL_MS < *wake) *wake = now + POLL_MS;
  s = &r->steps[r->step];
  if (s->module != ussr_module_id()) return USSR_RECONF_RUNNING;
  if (!r->acting) {
    if (r->step == 0 && now - r->since < USSR_RECONF_SETTLE_MS) return USSR_RECONF_RUNNING;
    if (s->op == 'o')
      atron_disconnect((uint8_t)s->arg);
    else if (s->op == 'c')
      atron_connect((uint8_t)s->arg);
    else if (s->op == 'r')
      atron_rotate((int8_t)s->arg);
    else
      atron_rotate_to_deg(s->arg);
    r->acting = 1, r->since = now;
    return USSR_RECONF_RUNNING;
  }
  if (now - r->since < SEEN_MS) return USSR_RECONF_RUNNING;
  if (step_done(s)) {
    r->acting = 0, r->from = 255, ++r->step;
    pass_on(r);
    return r->step >= r->n ? USSR_RECONF_DONE : USSR_RECONF_RUNNING;
  }
  if (now - r->since >= USSR_RECONF_STEP_TIMEOUT_MS) {
    /* the others are told it is over (they would wait for ever), this module reports the failure */
    ussr_log_int("reconf: step timed out", r->step);
    r->failed = 1, r->acting = 0, r->from = 255, r->step = r->n;
    pass_on(r);
    return USSR_RECONF_FAILED;
  }
  return USSR_RECONF_RUNNING;
}
