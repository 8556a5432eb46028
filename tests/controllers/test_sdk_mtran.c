/* SPDX-License-Identifier: MIT */
/* Host tests of the M-TRAN part of the controller SDK against a fake simulator: the child runs
 * mtran_* calls, the parent plays the simulator and checks every frame and the exit codes. */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fake_sim.h"
#include "ussr/atron.h"
#include "ussr/mtran.h"
#include "ussr/ussr.h"

#define HALF_PI_F 1.57079633f
#define RAD_PER_DEG 0.0174532925f

/* the child reports its own check failures in its last LOG line */
static int child_failures = 0;
#define CHILD_CHECK(cond) CHECK_INTO(child_failures, "child CHECK", cond)

/* ---- calls without a session fail softly -------------------------------------------------- */

static void test_closed(void) {
  CHECK(mtran_rotate_to_deg(0, 10) == USSR_E_CLOSED);
  CHECK(mtran_connect(0) == USSR_E_CLOSED);
  CHECK(mtran_angle_deg(0) == 0 && !mtran_is_rotating(1) && !mtran_is_connected(0));
  CHECK(mtran_is_male(0) && mtran_is_male(2) && !mtran_is_male(3) && !mtran_is_male(6));
}

/* ---- a whole session ---------------------------------------------------------------------- */

static void child_session(void) {
  CHILD_CHECK(ussr_init() == USSR_OK);
  /* facts */
  CHILD_CHECK(ussr_family() == USSR_FAMILY_MTRAN && ussr_connector_count() == 6 && ussr_joint_count() == 2);
  CHILD_CHECK(strcmp(ussr_module_name(), "m2") == 0);
  /* the first tick's state */
  CHILD_CHECK(mtran_angle_deg(0) == 29 && mtran_angle_deg(1) == -90 && mtran_angle_deg(2) == 0);
  CHILD_CHECK(mtran_angle_rad(1) == -HALF_PI_F && mtran_speed(0) == 0.25f && mtran_speed(1) == -0.5f);
  CHILD_CHECK(!mtran_is_rotating(0) && mtran_is_rotating(1) && !mtran_is_rotating(2));
  CHILD_CHECK(mtran_is_connected(3) && !mtran_is_connected(0) && mtran_is_latch_busy(1) && !mtran_is_latch_busy(0));
  CHILD_CHECK(mtran_is_nearby(0) && mtran_is_nearby(3) && !mtran_is_nearby(5) && !mtran_is_nearby(7));
  CHILD_CHECK(mtran_tilt_x() == 3 && mtran_tilt_y() == -4 && mtran_tilt_z() == 85);
  /* commands: each becomes one frame, in order */
  CHILD_CHECK(mtran_rotate_to_deg(1, 45) == USSR_OK);
  CHILD_CHECK(mtran_rotate_to_deg(0, 91) == USSR_E_ARG && mtran_rotate_to_deg(0, -91) == USSR_E_ARG);
  CHILD_CHECK(mtran_rotate_to_deg(2, 0) == USSR_E_ARG);
  CHILD_CHECK(mtran_rotate_to_rad(0, 1.6f) == USSR_E_ARG);
  CHILD_CHECK(mtran_rotate_to_deg(0, -90) == USSR_OK);
  CHILD_CHECK(mtran_home(1) == USSR_OK);
  CHILD_CHECK(mtran_connect(3) == USSR_E_ARG && mtran_connect(6) == USSR_E_ARG);
  CHILD_CHECK(mtran_connect(1) == USSR_OK);
  CHILD_CHECK(mtran_disconnect(0) == USSR_OK);
  CHILD_CHECK(mtran_rotate_continuous(1, 1.5f) == USSR_E_ARG && mtran_rotate_continuous(2, 0.5f) == USSR_E_ARG);
  CHILD_CHECK(mtran_rotate_continuous(1, -0.5f) == USSR_OK);
  CHILD_CHECK(mtran_stop(0) == USSR_OK && mtran_stop(2) == USSR_E_ARG);
  /* IR channels follow the nearby mask; an ATRON call does not fit this module */
  CHILD_CHECK(ussr_send(0, (const uint8_t*)"a", 1) == USSR_OK);
  CHILD_CHECK(ussr_send(5, (const uint8_t*)"a", 1) == USSR_E_NO_NEIGHBOUR);
  CHILD_CHECK(atron_rotate(1) == USSR_E_FAMILY && atron_connect(0) == USSR_E_FAMILY);
  /* wait for both joints: at least one step, then until the simulator says idle */
  CHILD_CHECK(mtran_wait_idle(USSR_FOREVER) == USSR_OK);
  CHILD_CHECK(ussr_time_ms() == 300 && mtran_angle_deg(1) == 45);
  /* proximity: SENSE once, readings from the next tick on */
  CHILD_CHECK(mtran_proximity(0) == 0);
  CHILD_CHECK(ussr_yield() == USSR_OK);
  CHILD_CHECK(mtran_proximity(0) == 200 && mtran_proximity(5) == 5 && mtran_proximity(6) == 0);
  ussr_log_int("failures=", child_failures);
  ussr_delay(1000);
  exit(50); /* not reached: BYE ends the program */
}

/* the payload of ROTATE_CONTINUOUS(joint, speed) */
static void expect_continuous(FakeSim* s, uint8_t joint, float speed) {
  uint8_t p[8];
  UssrCursor c = ussr_cursor(p, sizeof p);
  ussr_put_u8(&c, joint);
  ussr_put_f32(&c, speed);
  fake_expect(s, USSR_OP_ROTATE_CONTINUOUS, p, c.pos, "ROTATE_CONTINUOUS");
}

static void test_session(void) {
  FakeSim s;
  FakeMtran a;
  int code;
  memset(&a, 0, sizeof a);
  fake_listen(&s, 0);
  fake_fork(&s, 2, child_session);
  if (fake_accept(&s) != 0) {
    ++fake_failures;
    fake_close(&s);
    return;
  }
  fake_expect_hello(&s, 2);
  fake_welcome_joints(&s, USSR_PROTOCOL_VERSION, 2, 4, 77, 0, USSR_FAMILY_MTRAN, 6, 2, "m2", "");
  a.angle[0] = 0.5f, a.angle[1] = -HALF_PI_F, a.speed[0] = 0.25f, a.speed[1] = -0.5f;
  a.flags = USSR_MTRAN_ROTATING_1, a.connected = 0x08, a.latch = 0x02, a.nearby = 0x01;
  a.tilt[0] = 3, a.tilt[1] = -4, a.tilt[2] = 85;
  fake_tick_mtran(&s, 100, 0, &a);
  /* the first turn's commands */
  fake_expect_rotate_joint(&s, 1, 45 * RAD_PER_DEG, 0);
  fake_expect_rotate_joint(&s, 0, -HALF_PI_F, 0);
  fake_expect_rotate_joint(&s, 1, 0.0f, 0);
  fake_expect(&s, USSR_OP_CONNECT, (const uint8_t*)"\x01", 1, "CONNECT(1)");
  fake_expect(&s, USSR_OP_DISCONNECT, (const uint8_t*)"\x00", 1, "DISCONNECT(0)");
  expect_continuous(&s, 1, -0.5f);
  fake_expect(&s, USSR_OP_STOP, (const uint8_t*)"\x00", 1, "STOP(0)");
  fake_expect(&s, USSR_OP_SEND, (const uint8_t*)"\x00\x01" "a", 3, "SEND(0, a)");
  /* the idle wait: joint 1 still turning, then both still */
  fake_expect_sleep(&s, USSR_FOREVER, USSR_SLEEP_WAKE_ON_IDLE);
  a.flags = USSR_MTRAN_ROTATING_1, a.latch = 0;
  fake_tick_mtran(&s, 200, 0, &a);
  fake_expect_sleep(&s, USSR_FOREVER, USSR_SLEEP_WAKE_ON_IDLE);
  a.flags = 0, a.angle[1] = 45 * RAD_PER_DEG;
  fake_tick_mtran(&s, 300, 0, &a);
  /* proximity */
  fake_expect(&s, USSR_OP_SENSE, (const uint8_t*)"\x01", 1, "SENSE(proximity)");
  fake_expect_sleep(&s, 300, 0);
  a.with_proximity = 1, a.proximity[0] = 200, a.proximity[5] = 5;
  fake_tick_mtran(&s, 310, 0, &a);
  fake_expect_log(&s, "failures=0");
  fake_expect_sleep(&s, 1310, 0);
  fake_bye(&s);
  code = fake_wait(&s, 3000);
  if (code != 0) fprintf(stderr, "session: the controller ended with %d, expected 0\n", code);
  CHECK(code == 0);
  fake_close(&s);
}

/* an ATRON-sized sensor block for an M-TRAN is a protocol error: exit code 3 */
static void child_init_then_sleep(void) {
  if (ussr_init() != USSR_OK) exit(40);
  ussr_delay(1000);
  exit(41);
}

static void test_wrong_block(void) {
  FakeSim s;
  fake_listen(&s, 0);
  fake_fork(&s, 0, child_init_then_sleep);
  if (fake_accept(&s) == 0) {
    fake_expect_hello(&s, 0);
    fake_welcome_joints(&s, USSR_PROTOCOL_VERSION, 0, 1, 1, 0, USSR_FAMILY_MTRAN, 6, 2, "m0", "");
    fake_tick(&s, 0, 0, NULL); /* an ATRON block */
    CHECK(fake_wait(&s, 3000) == 3);
  } else {
    ++fake_failures;
  }
  fake_close(&s);
}

/* the handler's ussr_wake ends mtran_wait_idle early, as it ends atron_wait_idle and ussr_delay */
static void wake_on_packet(uint8_t channel, const uint8_t* data, uint8_t size) {
  (void)channel, (void)data, (void)size;
  ussr_wake();
}

static void child_wait_woken(void) {
  ussr_set_message_handler(wake_on_packet);
  if (ussr_init() != USSR_OK) exit(40);
  mtran_rotate_to_deg(0, 30);
  ussr_log_int("wait=", mtran_wait_idle(USSR_FOREVER));
  ussr_delay(1000);
  exit(41);
}

static void test_wait_idle_returns_when_woken(void) {
  FakeSim s;
  FakeMtran a;
  memset(&a, 0, sizeof a);
  fake_listen(&s, 0);
  fake_fork(&s, 0, child_wait_woken);
  if (fake_accept(&s) == 0) {
    fake_expect_hello(&s, 0);
    fake_welcome_joints(&s, USSR_PROTOCOL_VERSION, 0, 2, 1, 0, USSR_FAMILY_MTRAN, 6, 2, "m0", "");
    fake_tick_mtran(&s, 100, 0, NULL);
    fake_expect_rotate_joint(&s, 0, 30 * RAD_PER_DEG, 0);
    fake_expect_sleep(&s, USSR_FOREVER, USSR_SLEEP_WAKE_ON_IDLE | USSR_SLEEP_WAKE_ON_PACKET);
    /* still turning, but a packet came and the handler woke the wait: it returns USSR_WOKEN */
    a.flags = USSR_MTRAN_ROTATING_0;
    fake_tick_mtran(&s, 110, 1, &a);
    fake_packet(&s, 0, "x", 1);
    fake_expect_log(&s, "wait=1");
    fake_expect_sleep(&s, 1110, USSR_SLEEP_WAKE_ON_PACKET);
    fake_bye(&s);
    CHECK(fake_wait(&s, 3000) == 0);
  } else {
    ++fake_failures;
  }
  fake_close(&s);
}

int main(void) {
  test_closed();
  test_session();
  test_wrong_block();
  test_wait_idle_returns_when_woken();
  if (fake_failures)
    fprintf(stderr, "%d check(s) failed\n", fake_failures);
  else
    printf("M-TRAN SDK tests passed\n");
  return fake_failures ? 1 : 0;
}
