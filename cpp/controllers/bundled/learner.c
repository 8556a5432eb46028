/* SPDX-License-Identifier: MIT */
/* learner: the paper's distributed learning controller for ATRON and M-TRAN modules (Christensen,
 * Schultz, Stoy 2013). Every module runs it; all that a module knows comes through the SDK: its own
 * joints and the reward messages it receives. An M-TRAN module learns a gait table per actuator
 * (Sect. 3.3: two independent tables, set-points -30,0,30 by default); action mode is ATRON's.
 *
 * Arguments (key=value):
 *   strategy=normal|accelerated|random   Algorithm 1, Algorithm 2, or random actions (default accelerated)
 *   alpha=F epsilon=F                    learning rate and exploration (defaults 0.1 and 0.2, Table 1)
 *   explore=any|other                    an exploring pick draws any action, the greedy one included
 *                                        (default, the paper's "random action"), or one of the others
 *   q0=F,F,F                             initial estimates (default: the initialisation phase)
 *   disabled=1                           stay at home and never learn (Sect. 6.1's body modules)
 *   mode=action|table                    action-based (default) or gait-table learning (Sect. 3.3)
 *   turn=full|continuous                 action mode: each rotation is a full turn per iteration
 *                                        ending at home (default), or continuous rotation
 *   period_ms=N rows=N setpoints=F,...   table mode: iteration length (ATRON 7000, M-TRAN 1500), rows
 *                                        (5) and the set-points [deg] relative to the initial pose
 *                                        (ATRON -60,-30,0,30,60; M-TRAN -30,0,30)
 *   reward=radio|ir                      the reward arrives by radio to every module (default), or at
 *                                        one module and spreads over IR at 10 Hz (Sect. 5.3)
 *   reconf=SCRIPT [reconf_at=MS]         ATRON: the robot's self-reconfiguration (reconfig.h, e.g. the
 *                                        crawler into the quadruped "0o4,7o4,7o6,1t-90"), started by
 *                                        the message 'C' or at time MS; learning stops meanwhile
 *   fault_deg=N                          where a faulty module's joint stops, from home (default 90)
 *
 * Messages: reward 'R' u16 iteration f32 reward [m/s]; pause 'P'; learn (resume) 'L'; the IR state
 * beacon 'S' u8 learning u16 iteration f32 reward; detach 'D': the module opens every latch it has
 * closed, stops its joints where they are and learns no more (Sect. 6.7's lost limb); reconfigure
 * 'C' (and the step counter 'K', reconfig.h): learning stops, the modules do the script's steps, then
 * learning goes on with the Q values it had, each module's home now the quadrant its joint is at;
 * fault 'F': the joint turns fault_deg from home, holds there and learns no more until reactivate
 * 'A' (Sect. 6.6); reverse 'V' (action mode): the two rotations swap estimates and a turning joint
 * turns the other way (Sect. 6.8's regressing controller, Fig. 21, on modules with fixed actions).
 * Logs one line per iteration (per table row in
 * table mode; M-TRAN adds the actuator): "it=K R=reward [row=r [joint=j]] a=action q=Q0,Q1,..." */
#include "ussr/learning.h"
#include "ussr/atron.h"
#include "ussr/mtran.h"
#include "ussr/reconfig.h"
#include "ussr/ussr.h"

#define PI_F 3.14159265f
#define MAX_ROWS 8
#define MAX_JOINTS 2
#define BEACON_MS 100

enum { HOME_STOP = 0, RIGHT_ROTATE = 1, LEFT_ROTATE = 2, ACTIONS = 3 };

/* action mode: learners[0]; table mode: one per actuator and row, learners[joint * rows + row] */
static UssrLearner learners[MAX_JOINTS * MAX_ROWS];
static float setpoints[USSR_LEARN_MAX_ACTIONS];
static uint8_t rows = 1, joints = 1, mtran = 0, n_choices = ACTIONS, table_mode = 0, ir_mode = 0, continuous = 0;
static float home[MAX_JOINTS]; /* initial joint angles [rad] */
static float plan[3];          /* action mode: waypoints relative to home [rad] */
static uint8_t plan_len = 0, plan_next = 0;
static int8_t plan_dir = 0;

/* what the handler tells the main loop */
static uint8_t pending = 0, paused = 0, resumed = 0, learning_state = 1, detach = 0;
static uint8_t reconf_go = 0, fault_go = 0, reactivate_go = 0, reverse_go = 0;
static UssrReconf reconf;
static uint16_t iteration = 0;
static float reward = 0.0f;

static uint16_t get_u16(const uint8_t* p) { return (uint16_t)(p[0] | p[1] << 8); }
static float get_f32(const uint8_t* p) {
  union {
    uint32_t u;
    float f;
  } v;
  v.u = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
  return v.f;
}
static void put_f32(uint8_t* p, float f) {
  union {
    uint32_t u;
    float f;
  } v;
  v.f = f;
  p[0] = (uint8_t)v.u, p[1] = (uint8_t)(v.u >> 8), p[2] = (uint8_t)(v.u >> 16), p[3] = (uint8_t)(v.u >> 24);
}

static void on_message(uint8_t channel, const uint8_t* data, uint8_t size) {
  if (size == 7 && data[0] == 'R' && !ir_mode) {
    iteration = get_u16(data + 1), reward = get_f32(data + 3), pending = 1;
  } else if (size == 8 && data[0] == 'S' && ir_mode) {
    /* a newer time-step, from the supervisor or a neighbour */
    uint16_t step = get_u16(data + 2);
    if ((int16_t)(step - iteration) <= 0) return; /* not newer (wrap-safe) */
    iteration = step, learning_state = data[1], reward = get_f32(data + 4), pending = 1;
    paused = (uint8_t)!learning_state;
  } else if (size == 1 && data[0] == 'D') {
    detach = 1;
  } else if (size == 1 && data[0] == 'C') {
    reconf_go = 1;
  } else if (size == 1 && data[0] == 'F') {
    fault_go = 1;
  } else if (size == 1 && data[0] == 'A') {
    reactivate_go = 1;
  } else if (size == 1 && data[0] == 'V') {
    reverse_go = 1;
  } else if (!mtran && ussr_reconf_handle(&reconf, channel, data, size)) {
    /* woken by the helper when the step is newer */
    return;
  } else if (size == 1 && (data[0] == 'P' || data[0] == 'L')) {
    if (paused && data[0] == 'L') resumed = 1;
    paused = data[0] == 'P';
  } else {
    return;
  }
  ussr_wake();
}

static float wrap(float a) {
  while (a > PI_F) a -= 2.0f * PI_F;
  while (a <= -PI_F) a += 2.0f * PI_F;
  return a;
}

/* start an action-mode action: HomeStop, or a turn that ends at home */
static void start_action(uint8_t a) {
  float rel = wrap(atron_angle_rad() - home[0]);
  plan_len = 0, plan_next = 0, plan_dir = 0;
  if (a == HOME_STOP) {
    atron_rotate_to_rad(home[0], 0);
    return;
  }
  plan_dir = a == RIGHT_ROTATE ? -1 : 1; /* right = clockwise = negative */
  if (continuous) {
    atron_rotate_continuous((float)plan_dir);
    return;
  }
  /* a full turn from home: out to the far side and round to home; from elsewhere, home first */
  if (rel > -0.5f * PI_F && rel < 0.5f * PI_F) {
    plan[0] = PI_F, plan[1] = 0.0f, plan_len = 2;
  } else {
    plan[0] = 0.0f, plan[1] = PI_F, plan[2] = 0.0f, plan_len = 3;
  }
  atron_rotate_to_rad(home[0] + plan[0], plan_dir);
  plan_next = 1;
}

static void log_learner(uint8_t index, const UssrLearner* l) {
  char line[150];
  uint8_t i;
  UssrText t = ussr_text(line, sizeof line);
  ussr_text_str(&t, "it=");
  ussr_text_int(&t, (int32_t)l->iterations);
  ussr_text_str(&t, " R=");
  ussr_text_float(&t, reward, 6);
  if (table_mode) {
    ussr_text_str(&t, " row=");
    ussr_text_int(&t, index % rows);
  }
  if (mtran) {
    ussr_text_str(&t, " joint=");
    ussr_text_int(&t, index / rows);
  }
  ussr_text_str(&t, " a=");
  ussr_text_int(&t, l->current);
  ussr_text_str(&t, " q=");
  for (i = 0; i < l->n; ++i) {
    if (i) ussr_text_str(&t, ",");
    ussr_text_float(&t, l->q[i], 6);
  }
  ussr_log(line);
}

/* move actuator j to angle [rad] (M-TRAN: within its limits) */
static void actuate(uint8_t j, float angle) {
  const float limit = (float)MTRAN_LIMIT_DEG * (PI_F / 180.0f);
  if (!mtran) {
    atron_rotate_to_rad(angle, 0);
    return;
  }
  if (angle > limit) angle = limit;
  if (angle < -limit) angle = -limit;
  mtran_rotate_to_rad(j, angle);
}

static void go_home(void) {
  uint8_t j;
  for (j = 0; j < joints; ++j) actuate(j, home[j]);
}

/* table mode: each actuator to the set-point its learner of row r chose */
static void apply_row(uint8_t r) {
  uint8_t j;
  for (j = 0; j < joints; ++j) actuate(j, home[j] + setpoints[learners[j * rows + r].current] * (PI_F / 180.0f));
}

static void beacon(void) {
  uint8_t msg[8], c;
  msg[0] = 'S', msg[1] = learning_state, msg[2] = (uint8_t)iteration, msg[3] = (uint8_t)(iteration >> 8);
  put_f32(msg + 4, reward);
  for (c = 0; c < ussr_connector_count(); ++c)
    if (mtran ? mtran_is_nearby(c) : atron_is_nearby(c)) ussr_send(c, msg, sizeof msg);
}

/* leave the robot: open our latches, stop, and stay out of the learning for good */
static void leave_robot(void) {
  uint8_t c, j;
  for (c = 0; c < ussr_connector_count(); ++c)
    if (mtran ? mtran_is_connected(c) : atron_is_connected(c))
      (void)(mtran ? mtran_disconnect(c) : atron_disconnect(c));
  for (j = 0; j < joints; ++j) (void)(mtran ? mtran_stop(j) : atron_stop());
  ussr_log("learner: detached");
  ussr_set_message_handler(0);
  for (;;) ussr_delay(USSR_FOREVER);
}

static uint8_t parse_explore(void) {
  if (ussr_arg_is("explore", "other")) return USSR_LEARN_EXPLORE_OTHER;
  if (ussr_arg_has("explore") && !ussr_arg_is("explore", "any")) ussr_log("learner: unknown explore, using any");
  return USSR_LEARN_EXPLORE_ANY;
}

static uint8_t parse_strategy(void) {
  if (ussr_arg_is("strategy", "normal")) return USSR_LEARN_NORMAL;
  if (ussr_arg_is("strategy", "random")) return USSR_LEARN_RANDOM;
  if (ussr_arg_has("strategy") && !ussr_arg_is("strategy", "accelerated"))
    ussr_log("learner: unknown strategy, using accelerated");
  return USSR_LEARN_ACCELERATED;
}

int main(void) {
  float q0[USSR_LEARN_MAX_ACTIONS], alpha, epsilon, fault_rad;
  uint8_t strategy, explore, have_q0, r, row = 0, n_learners, reconfiguring = 0, faulty = 0;
  uint32_t period, start, next_beacon, reconf_at;
  char script[128];
  if (ussr_init() != USSR_OK) return 2;
  mtran = ussr_family() == USSR_FAMILY_MTRAN;
  joints = mtran ? MTRAN_JOINTS : 1;
  for (r = 0; r < joints; ++r) home[r] = mtran ? mtran_angle_rad(r) : atron_angle_rad();
  if (ussr_arg_is("disabled", "1")) {
    /* stopped at home, deaf to rewards */
    go_home();
    for (;;) ussr_delay(USSR_FOREVER);
  }
  strategy = parse_strategy();
  alpha = ussr_arg_float("alpha", 0.1f);
  epsilon = ussr_arg_float("epsilon", 0.2f);
  explore = parse_explore();
  table_mode = ussr_arg_is("mode", "table");
  if (mtran && !table_mode) {
    /* M-TRAN's joints are limited: the paper learns gait tables for it (Sect. 6.5) */
    if (ussr_arg_has("mode")) ussr_log("learner: M-TRAN learns gait tables, using mode=table");
    table_mode = 1;
  }
  ir_mode = ussr_arg_is("reward", "ir");
  continuous = ussr_arg_is("turn", "continuous");
  fault_rad = (float)ussr_arg_int("fault_deg", 90) * (PI_F / 180.0f);
  reconf_at = (uint32_t)ussr_arg_int("reconf_at", 0);
  if (ussr_arg_copy("reconf", script, sizeof script) >= 0 && (mtran || ussr_reconf_load(&reconf, script) < 0)) {
    ussr_log("learner: bad reconf script (ATRON only), ignored");
    reconf_at = 0;
  }
  period = (uint32_t)ussr_arg_int("period_ms", mtran ? 1500 : 7000);
  if (table_mode) {
    static const float atron_points[5] = {-60.0f, -30.0f, 0.0f, 30.0f, 60.0f};
    static const float mtran_points[3] = {-30.0f, 0.0f, 30.0f};
    rows = (uint8_t)ussr_arg_int("rows", 5);
    if (rows < 1 || rows > MAX_ROWS) rows = 5;
    n_choices = ussr_arg_floats("setpoints", setpoints, USSR_LEARN_MAX_ACTIONS);
    if (n_choices == 0)
      for (n_choices = 0; n_choices < (mtran ? 3 : 5); ++n_choices)
        setpoints[n_choices] = mtran ? mtran_points[n_choices] : atron_points[n_choices];
  }
  n_learners = (uint8_t)(joints * rows);
  have_q0 = ussr_arg_floats("q0", q0, USSR_LEARN_MAX_ACTIONS) == n_choices;
  for (r = 0; r < n_learners; ++r)
    ussr_learn_init(&learners[r], n_choices, strategy, alpha, epsilon, explore, have_q0 ? q0 : 0, ussr_random_u32);
  ussr_set_message_handler(on_message);

  /* move first, log after: on an MCU the log lines take time the joints should not wait for */
  start = ussr_time_ms();
  next_beacon = start + BEACON_MS;
  if (table_mode)
    apply_row(0);
  else
    start_action(learners[0].current);
  for (r = 0; r < n_learners; ++r) log_learner(r, &learners[r]); /* it=0: the first choices */
  for (;;) {
    uint32_t now = ussr_time_ms(), wake = USSR_FOREVER;
    if (detach) leave_robot();
    if ((reconf_go || (reconf_at && now >= reconf_at)) && reconf.n && !reconf.started) ussr_reconf_start(&reconf);
    reconf_go = 0;
    if (reconf.started && !reconfiguring && reconf.n && reconf.step < reconf.n) {
      /* the reconfiguration begins (by 'C', the time, or a step from a neighbour): hold at home */
      reconfiguring = 1, plan_len = 0;
      go_home();
    }
    if (reconfiguring) {
      uint8_t st = ussr_reconf_poll(&reconf, &wake);
      pending = 0; /* no learning meanwhile */
      if (st == USSR_RECONF_DONE || st == USSR_RECONF_FAILED) {
        /* learning goes on from the new shape: home is the quadrant the joint stands at */
        reconfiguring = 0, resumed = 1;
        home[0] = (float)atron_quadrant() * (0.5f * PI_F);
        ussr_log(st == USSR_RECONF_DONE ? "learner: reconfigured" : "learner: reconfiguration failed");
      } else {
        ussr_delay_until(wake);
        continue;
      }
    }
    if (fault_go) {
      /* a module fault: stopped off home, deaf to rewards */
      uint8_t j;
      fault_go = 0, faulty = 1, plan_len = 0;
      for (j = 0; j < joints; ++j) actuate(j, home[j] + fault_rad);
      ussr_log("learner: fault");
    }
    if (reactivate_go) {
      reactivate_go = 0;
      if (faulty) faulty = 0, resumed = 1, ussr_log("learner: reactivated");
    }
    if (reverse_go && !table_mode) {
      UssrLearner* l = &learners[0];
      float q = l->q[RIGHT_ROTATE];
      l->q[RIGHT_ROTATE] = l->q[LEFT_ROTATE], l->q[LEFT_ROTATE] = q;
      if (l->current != HOME_STOP) {
        l->current = l->current == RIGHT_ROTATE ? LEFT_ROTATE : RIGHT_ROTATE;
        if (!faulty && !paused) start_action(l->current);
      }
      ussr_log("learner: reversed");
    }
    reverse_go = 0;
    if (faulty) {
      pending = 0;
      ussr_delay_until(wake);
      continue;
    }
    if (pending) {
      /* a new reward: learn from the iteration that ended, start the next one */
      pending = 0;
      if (!paused) {
        for (r = 0; r < n_learners; ++r) ussr_learn_reward(&learners[r], reward, ussr_random_u32);
        start = now, row = 0;
        if (table_mode)
          apply_row(0);
        else
          start_action(learners[0].current);
        for (r = 0; r < n_learners; ++r) log_learner(r, &learners[r]);
      }
    }
    if (paused) {
      plan_len = 0;
      go_home();
    } else if (resumed) {
      /* learning goes on: the iteration restarts with the action it had */
      resumed = 0, start = now, row = 0;
      if (table_mode)
        apply_row(0);
      else
        start_action(learners[0].current);
    }
    if (table_mode && !paused) {
      /* rows in turn, each for period / rows, until the next reward */
      uint8_t now_row = ussr_learn_row(now - start, period, rows);
      if (now_row != row) row = now_row, apply_row(row);
      if (row + 1u < rows) wake = start + (uint32_t)(((uint64_t)period * (row + 1u)) / rows);
    }
    if (ir_mode) {
      if (now >= next_beacon) beacon(), next_beacon = now + BEACON_MS;
      if (next_beacon < wake) wake = next_beacon;
    }
    if (reconf_at && reconf.n && !reconf.started && reconf_at < wake) wake = reconf_at > now ? reconf_at : now;
    if (!table_mode && plan_next < plan_len) {
      /* on to the next waypoint once the last is reached (or the next reward comes) */
      if (atron_wait_idle(wake == USSR_FOREVER ? USSR_FOREVER : wake - now) == USSR_OK && !pending) {
        atron_rotate_to_rad(home[0] + plan[plan_next], plan_dir);
        ++plan_next;
      }
    } else {
      ussr_delay_until(wake);
    }
  }
}
