/* SPDX-License-Identifier: MIT */
/* Host tests of the controller SDK against a fake simulator: the child process runs SDK calls,
 * the parent plays the simulator and checks every frame, the handler, and the exit codes. */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fake_sim.h"
#include "ussr/atron.h"
#include "ussr/ussr.h"

#define PI_F 3.14159265f

/* the child reports its own check failures in its last LOG line */
static int child_failures = 0;
#define CHILD_CHECK(cond) CHECK_INTO(child_failures, "child CHECK", cond)

/* ---- text formatting (in process, no session) --------------------------------------------- */

static void test_text(void) {
  char buf[32], small[6];
  UssrText t = ussr_text(buf, sizeof buf);
  ussr_text_int(&t, -2147483647 - 1);
  CHECK(strcmp(buf, "-2147483648") == 0);
  t = ussr_text(buf, sizeof buf);
  ussr_text_str(&t, "x=");
  ussr_text_hex(&t, 0x7f, 4);
  ussr_text_str(&t, " ");
  ussr_text_hex(&t, 0xdeadbeefu, 0);
  CHECK(strcmp(buf, "x=007f deadbeef") == 0);
  t = ussr_text(buf, sizeof buf);
  ussr_text_float(&t, -1.25f, 1);
  ussr_text_str(&t, " ");
  ussr_text_float(&t, 2.9996f, 3);
  ussr_text_str(&t, " ");
  ussr_text_float(&t, 7.0f, 0);
  CHECK(strcmp(buf, "-1.3 3.000 7") == 0 || strcmp(buf, "-1.2 3.000 7") == 0);
  /* fractions keep their leading zeros, integers have none */
  t = ussr_text(buf, sizeof buf);
  ussr_text_float(&t, 0.004659f, 6);
  ussr_text_str(&t, " ");
  ussr_text_int(&t, 0);
  ussr_text_str(&t, " ");
  ussr_text_int(&t, 1000000007);
  CHECK(strcmp(buf, "0.004659 0 1000000007") == 0);
  /* full buffers cut and stay terminated */
  t = ussr_text(small, sizeof small);
  ussr_text_str(&t, "abcdefgh");
  CHECK(strcmp(small, "abcde") == 0 && t.len == 5);
  /* calls without a session fail softly */
  CHECK(ussr_log("x") == USSR_E_CLOSED);
  CHECK(ussr_send(0, (const uint8_t*)"x", 1) == USSR_E_CLOSED);
  CHECK(atron_rotate(1) == USSR_E_CLOSED);
  CHECK(ussr_arg_int("a", 5) == 5);
}

/* ---- a whole session ---------------------------------------------------------------------- */

static int handled = 0;
static int8_t delay_in_handler = 0;

static void handler(uint8_t channel, const uint8_t* data, uint8_t size) {
  char line[40];
  UssrText t = ussr_text(line, sizeof line);
  ++handled;
  ussr_text_str(&t, "got ch=");
  ussr_text_int(&t, channel);
  ussr_text_str(&t, " size=");
  ussr_text_int(&t, size);
  ussr_text_str(&t, " ");
  ussr_text_str(&t, size == 2 && data[0] == 'x' && data[1] == 'y' ? "xy" : "?");
  ussr_log(line);
  ussr_send(channel, (const uint8_t*)"ok", 2);
  delay_in_handler = ussr_delay(10);
}

static const char* session_args =
    "speed=0.75 n=-42 action=right flag big=2.5e3 neg=-.5 bad=1x n2=2147483648 dup=1 dup=2";

static void child_session(void) {
  uint8_t big[200];
  char word[8];
  float f;
  uint32_t r;
  CHILD_CHECK(ussr_init() == USSR_OK);
  CHILD_CHECK(ussr_init() == USSR_OK); /* again: no new session */
  /* facts and arguments */
  CHILD_CHECK(ussr_module_id() == 3 && ussr_module_count() == 4);
  CHILD_CHECK(strcmp(ussr_module_name(), "leg3") == 0);
  CHILD_CHECK(ussr_family() == USSR_FAMILY_ATRON && ussr_connector_count() == 8 && ussr_joint_count() == 1);
  CHILD_CHECK(strcmp(ussr_args(), session_args) == 0);
  CHILD_CHECK(ussr_arg_float("speed", 0.0f) == 0.75f);
  CHILD_CHECK(ussr_arg_int("n", 0) == -42);
  CHILD_CHECK(ussr_arg_is("action", "right") && !ussr_arg_is("action", "righ"));
  CHILD_CHECK(!ussr_arg_is("action", "left") && !ussr_arg_is("speed", "0.7"));
  CHILD_CHECK(ussr_arg_has("flag") && !ussr_arg_has("fla") && !ussr_arg_has("missing"));
  CHILD_CHECK(ussr_arg_int("bad", 7) == 7 && ussr_arg_float("bad", 7.0f) == 7.0f);
  CHILD_CHECK(ussr_arg_float("big", 0.0f) == 2500.0f && ussr_arg_float("neg", 0.0f) == -0.5f);
  CHILD_CHECK(ussr_arg_int("n2", 9) == 9);  /* overflow */
  CHILD_CHECK(ussr_arg_int("dup", 0) == 2); /* the last one wins */
  CHILD_CHECK(ussr_arg_float("n", 0.0f) == -42.0f);
  CHILD_CHECK(ussr_arg_copy("action", word, sizeof word) == 5 && strcmp(word, "right") == 0);
  CHILD_CHECK(ussr_arg_copy("action", word, 5) == USSR_E_SIZE);
  CHILD_CHECK(ussr_arg_copy("missing", word, sizeof word) == USSR_E_ARG);
  CHILD_CHECK(ussr_time_ms() == 100);
  CHILD_CHECK(atron_angle_deg() == 0 && atron_quadrant() == 0 && !atron_is_rotating());
  CHILD_CHECK(atron_tilt_x() == -5 && atron_tilt_y() == 10 && atron_tilt_z() == 90);
  CHILD_CHECK(atron_is_nearby(0) && atron_is_nearby(4) && !atron_is_nearby(1) && atron_is_connected(4));
  CHILD_CHECK(atron_is_male(0) && !atron_is_male(1) && !atron_is_male(8));
  /* commands: each becomes one frame, in order */
  ussr_log("hello");
  ussr_log_int("n=", -42);
  CHILD_CHECK(atron_rotate(1) == USSR_OK);
  CHILD_CHECK(ussr_send(0, (const uint8_t*)"abc", 3) == USSR_OK);
  CHILD_CHECK(ussr_send(1, (const uint8_t*)"abc", 3) == USSR_E_NO_NEIGHBOUR);
  CHILD_CHECK(ussr_send(4, (const uint8_t*)"d", 1) == USSR_OK);
  CHILD_CHECK(ussr_send(USSR_CHANNEL_RADIO, (const uint8_t*)"r", 1) == USSR_OK);
  CHILD_CHECK(ussr_send(9, (const uint8_t*)"abc", 3) == USSR_E_ARG);
  memset(big, 0, sizeof big);
  CHILD_CHECK(ussr_send(0, big, USSR_MAX_PACKET + 1) == USSR_E_SIZE);
  CHILD_CHECK(ussr_send(0, NULL, 1) == USSR_E_ARG);
  CHILD_CHECK(ussr_send(0, big, 0) == USSR_E_SIZE); /* the simulator takes no empty packets */
  CHILD_CHECK(atron_connect(1) == USSR_E_ARG && atron_connect(8) == USSR_E_ARG);
  CHILD_CHECK(atron_connect(2) == USSR_OK);
  CHILD_CHECK(atron_disconnect(3) == USSR_E_ARG);
  CHILD_CHECK(atron_rotate_continuous(1.5f) == USSR_E_ARG && atron_rotate(0) == USSR_E_ARG);
  CHILD_CHECK(atron_rotate_degrees(360) == USSR_E_ARG);
  CHILD_CHECK(atron_rotate_continuous(-0.5f) == USSR_OK);
  CHILD_CHECK(atron_stop() == USSR_OK);
  /* a delay interrupted by a packet: the handler runs, its commands join that turn */
  ussr_set_message_handler(handler);
  CHILD_CHECK(ussr_delay(500) == USSR_OK);
  CHILD_CHECK(ussr_time_ms() == 600 && handled == 1 && delay_in_handler == USSR_E_BUSY);
  /* wait for a rotation: at least one step, then until the simulator says idle */
  CHILD_CHECK(atron_rotate_to_deg(-270) == USSR_OK);
  CHILD_CHECK(atron_wait_idle(USSR_FOREVER) == USSR_OK);
  CHILD_CHECK(ussr_time_ms() == 700 && atron_angle_deg() == 90 && atron_quadrant() == 1);
  CHILD_CHECK(atron_rotate_degrees(-90) == USSR_OK);
  CHILD_CHECK(atron_wait_idle(50) == USSR_E_TIMEOUT && ussr_time_ms() == 750);
  /* proximity: SENSE once, readings from the next tick on */
  CHILD_CHECK(atron_proximity(0) == 0);
  CHILD_CHECK(atron_proximity(1) == 0);
  CHILD_CHECK(ussr_yield() == USSR_OK);
  CHILD_CHECK(atron_proximity(0) == 200 && atron_proximity(7) == 7 && atron_proximity(8) == 0);
  /* random numbers in range */
  f = ussr_random_float();
  r = ussr_random_below(10);
  CHILD_CHECK(f >= 0.0f && f < 1.0f && r < 10 && ussr_random_below(0) == 0 && ussr_random_below(1) == 0);
  ussr_log_int("failures=", child_failures);
  ussr_delay(1000);
  exit(50); /* not reached: BYE ends the program */
}

static void test_session(void) {
  FakeSim s;
  FakeAtron a;
  uint8_t p[16];
  int code;
  memset(&a, 0, sizeof a);
  fake_listen(&s, 0);
  fake_fork(&s, 3, child_session);
  if (fake_accept(&s) != 0) {
    ++fake_failures;
    fake_close(&s);
    return;
  }
  fake_expect_hello(&s, 3);
  fake_welcome(&s, USSR_PROTOCOL_VERSION, 3, 4, 1234, 0, USSR_FAMILY_ATRON, 8, "leg3", session_args);
  a.nearby = 0x05, a.connected = 0x10, a.tilt[0] = -5, a.tilt[1] = 10, a.tilt[2] = 90;
  fake_tick(&s, 100, 0, &a);
  /* the first turn's commands */
  fake_expect_log(&s, "hello");
  fake_expect_log(&s, "n=-42");
  fake_expect_rotate_to(&s, PI_F / 2, 1);
  fake_expect(&s, USSR_OP_SEND, (const uint8_t*)"\x00\x03" "abc", 5, "SEND(0, abc)");
  fake_expect(&s, USSR_OP_SEND, (const uint8_t*)"\x04\x01" "d", 3, "SEND(4, d)");
  fake_expect(&s, USSR_OP_SEND, (const uint8_t*)"\xff\x01" "r", 3, "SEND(radio, r)");
  fake_expect(&s, USSR_OP_CONNECT, (const uint8_t*)"\x02", 1, "CONNECT(2)");
  {
    UssrCursor c = ussr_cursor(p, sizeof p);
    ussr_put_u8(&c, 0);
    ussr_put_f32(&c, -0.5f);
    fake_expect(&s, USSR_OP_ROTATE_CONTINUOUS, p, c.pos, "ROTATE_CONTINUOUS(0, -0.5)");
  }
  fake_expect(&s, USSR_OP_STOP, (const uint8_t*)"\x00", 1, "STOP(0)");
  /* delay 500 with a handler: wake on packet */
  fake_expect_sleep(&s, 600, USSR_SLEEP_WAKE_ON_PACKET);
  a.nearby = 0x04;
  fake_tick(&s, 200, 1, &a);
  fake_packet(&s, 2, "xy", 2);
  fake_expect_log(&s, "got ch=2 size=2 xy");
  fake_expect(&s, USSR_OP_SEND, (const uint8_t*)"\x02\x02" "ok", 4, "SEND(2, ok) from the handler");
  fake_expect_sleep(&s, 600, USSR_SLEEP_WAKE_ON_PACKET); /* asleep again, same deadline */
  fake_tick(&s, 600, 0, &a);
  /* rotate to -270 = 90 degrees, the shortest way, then the idle wait */
  fake_expect_rotate_to(&s, PI_F / 2, 0);
  fake_expect_sleep(&s, USSR_FOREVER, USSR_SLEEP_WAKE_ON_IDLE | USSR_SLEEP_WAKE_ON_PACKET);
  a.flags = USSR_ATRON_ROTATING, a.angle = 0.5f;
  fake_tick(&s, 610, 0, &a);
  fake_expect_sleep(&s, USSR_FOREVER, USSR_SLEEP_WAKE_ON_IDLE | USSR_SLEEP_WAKE_ON_PACKET);
  a.flags = 0, a.angle = PI_F / 2;
  fake_tick(&s, 700, 0, &a);
  /* relative -90 from 90: to 0 the negative way; the wait times out at 750 */
  fake_expect_rotate_to(&s, 0.0f, -1);
  fake_expect_sleep(&s, 750, USSR_SLEEP_WAKE_ON_IDLE | USSR_SLEEP_WAKE_ON_PACKET);
  a.flags = USSR_ATRON_ROTATING;
  fake_tick(&s, 750, 0, &a);
  /* proximity */
  fake_expect(&s, USSR_OP_SENSE, (const uint8_t*)"\x01", 1, "SENSE(proximity)");
  fake_expect_sleep(&s, 750, USSR_SLEEP_WAKE_ON_PACKET);
  a.with_proximity = 1, a.proximity[0] = 200, a.proximity[7] = 7;
  fake_tick(&s, 760, 0, &a);
  fake_expect_log(&s, "failures=0");
  fake_expect_sleep(&s, 1760, USSR_SLEEP_WAKE_ON_PACKET);
  fake_bye(&s);
  code = fake_wait(&s, 3000);
  if (code != 0) fprintf(stderr, "session: the controller ended with %d, expected 0\n", code);
  CHECK(code == 0);
  fake_close(&s);
}

/* ---- faults: each is a fresh controller ----------------------------------------------------- */

static void child_init_then_sleep(void) {
  if (ussr_init() != USSR_OK) exit(40);
  ussr_delay(1000);
  ussr_delay(1000);
  exit(41);
}

enum {
  BAD_SENSOR_LENGTH,
  BAD_FRAME_LENGTH,
  BAD_OPCODE,
  BAD_TICK_LENGTH,
  BAD_PACKET,
  BYE_PAYLOAD,
  HANG_UP,
  WELCOME_CONNECTORS,
  WELCOME_NAME,
  WELCOME_TRUNCATED
};

/* a WELCOME the codec would not write: encoded right, then spoiled byte by byte */
static void bad_welcome(FakeSim* s, int how) {
  uint8_t w[USSR_MAX_FRAME + 2];
  UssrCursor c = ussr_cursor(w, sizeof w);
  UssrWelcome m;
  memset(&m, 0, sizeof m);
  m.version = USSR_PROTOCOL_VERSION, m.module_count = 1, m.family = USSR_FAMILY_ATRON, m.connectors = 8;
  m.joints = 1, m.name_size = 31, m.name = (const uint8_t*)"nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn", m.args = w;
  CHECK(ussr_encode_welcome(&c, &m) == USSR_OK);
  /* [u16 length][opcode] then version 2, module 2, count 2, seed 4, time 4, family, connectors, joints, name */
  if (how == WELCOME_CONNECTORS) w[18] = 9; /* an ATRON has 8 */
  if (how == WELCOME_NAME) w[20] = 32;      /* above USSR_MAX_NAME, bytes or not */
  if (how == WELCOME_TRUNCATED) --c.pos, --w[0];
  fake_send_raw(s, w, c.pos);
}

/* run one session that the simulator spoils at the first sleep; returns the exit code */
static int spoiled(int how) {
  FakeSim s;
  FakeAtron a;
  int code;
  memset(&a, 0, sizeof a);
  fake_listen(&s, 0);
  fake_fork(&s, 0, child_init_then_sleep);
  if (fake_accept(&s) != 0) {
    fake_close(&s);
    return -2;
  }
  fake_expect_hello(&s, 0);
  if (how >= WELCOME_CONNECTORS) {
    bad_welcome(&s, how);
    code = fake_wait(&s, 3000);
    fake_close(&s);
    return code;
  }
  fake_welcome(&s, USSR_PROTOCOL_VERSION, 0, 1, 1, 0, USSR_FAMILY_ATRON, 8, "m0", "");
  if (how == BAD_SENSOR_LENGTH) {
    /* TICK with a 5-byte sensor block */
    const uint8_t tick[] = {12, 0, USSR_OP_TICK, 0, 0, 0, 0, 0, 5, 1, 2, 3, 4, 5};
    fake_send_raw(&s, tick, sizeof tick);
  } else {
    fake_tick(&s, 0, 0, &a);
    fake_expect_sleep(&s, 1000, 0);
    if (how == BAD_FRAME_LENGTH) {
      const uint8_t junk[] = {0xff, 0xff, USSR_OP_TICK, 0};
      fake_send_raw(&s, junk, sizeof junk);
    } else if (how == BAD_OPCODE) {
      const uint8_t frame[] = {2, 0, 0x55, 0};
      fake_send_raw(&s, frame, sizeof frame);
    } else if (how == BAD_TICK_LENGTH) {
      /* one byte after the sensor block */
      uint8_t tick[40];
      UssrCursor c = ussr_cursor(tick, sizeof tick);
      uint16_t start = ussr_frame_begin(&c, USSR_OP_TICK);
      ussr_put_u32(&c, 10);
      ussr_put_u8(&c, 0);
      ussr_put_u8(&c, USSR_ATRON_SENSOR_BYTES);
      while (c.pos < start + 3 + 6 + USSR_ATRON_SENSOR_BYTES + 1) ussr_put_u8(&c, 0);
      ussr_frame_end(&c, start);
      fake_send_raw(&s, tick, c.pos);
    } else if (how == BAD_PACKET) {
      /* a PACKET that claims 5 bytes and carries 2 */
      const uint8_t packet[] = {5, 0, USSR_OP_PACKET, 0, 5, 'a', 'b'};
      fake_tick(&s, 10, 1, &a);
      fake_send_raw(&s, packet, sizeof packet);
    } else if (how == BYE_PAYLOAD) {
      const uint8_t bye[] = {2, 0, USSR_OP_BYE, 0};
      fake_send_raw(&s, bye, sizeof bye);
    } else {
      fake_hangup(&s);
    }
  }
  code = fake_wait(&s, 3000);
  fake_close(&s);
  return code;
}

static void test_faults(void) {
  CHECK(spoiled(BAD_SENSOR_LENGTH) == 3);
  CHECK(spoiled(BAD_FRAME_LENGTH) == 3);
  CHECK(spoiled(BAD_OPCODE) == 3);
  CHECK(spoiled(BAD_TICK_LENGTH) == 3);
  CHECK(spoiled(BAD_PACKET) == 3);
  CHECK(spoiled(BYE_PAYLOAD) == 3);
  CHECK(spoiled(HANG_UP) == 0);
  CHECK(spoiled(WELCOME_CONNECTORS) == 3);
  CHECK(spoiled(WELCOME_NAME) == 3);
  CHECK(spoiled(WELCOME_TRUNCATED) == 3);
}

/* REFUSE: init says so; waiting without a session then exits with 2 */
static void child_refused(void) {
  if (ussr_init() != USSR_E_REFUSED) exit(40);
  ussr_delay(10);
  exit(41);
}

static void test_refuse(void) {
  FakeSim s;
  const uint8_t refuse[] = {6, 0, USSR_OP_REFUSE, 4, 'f', 'u', 'l', 'l'};
  fake_listen(&s, 0);
  fake_fork(&s, 7, child_refused);
  if (fake_accept(&s) == 0) {
    fake_expect_hello(&s, 7);
    fake_send_raw(&s, refuse, sizeof refuse);
    fake_hangup(&s);
    CHECK(fake_wait(&s, 3000) == 2);
  } else {
    ++fake_failures;
  }
  fake_close(&s);
}

/* another protocol version: init returns USSR_E_VERSION after saying BYE */
static void child_version(void) { exit(ussr_init() == USSR_E_VERSION ? 0 : 40); }

static void test_version(void) {
  FakeSim s;
  fake_listen(&s, 0);
  fake_fork(&s, -1, child_version);
  if (fake_accept(&s) == 0) {
    fake_expect_hello(&s, USSR_ANY_MODULE);
    fake_welcome(&s, USSR_PROTOCOL_VERSION + 1, 0, 1, 1, 0, USSR_FAMILY_ATRON, 8, "m0", "");
    fake_expect(&s, USSR_OP_BYE, (const uint8_t*)"", 0, "BYE");
    CHECK(fake_wait(&s, 3000) == 0);
  } else {
    ++fake_failures;
  }
  fake_close(&s);
}

/* the environment: missing or bad variables and an absent simulator exit with 2 */
static void child_env_case(void) {
  ussr_init();
  exit(40);
}

static int env_case(const char* socket_spec, const char* module) {
  FakeSim s;
  int code;
  memset(&s, 0, sizeof s);
  s.listen_fd = -1, s.fd = -1;
  fflush(NULL);
  s.child = fork();
  if (s.child == 0) {
    if (socket_spec)
      setenv("USSR_SOCKET", socket_spec, 1);
    else
      unsetenv("USSR_SOCKET");
    if (module)
      setenv("USSR_MODULE", module, 1);
    else
      unsetenv("USSR_MODULE");
    child_env_case();
  }
  code = fake_wait(&s, 3000);
  return code;
}

static void test_environment(void) {
  CHECK(env_case(NULL, NULL) == 2);
  CHECK(env_case("", NULL) == 2);
  CHECK(env_case("unix:/nonexistent/ussr.sock", NULL) == 2);
  CHECK(env_case("/nonexistent/ussr.sock", NULL) == 2);
  CHECK(env_case("tcp:127.0.0.1", NULL) == 2);
  CHECK(env_case("tcp:127.0.0.1:x1", NULL) == 2);
  CHECK(env_case("tcp:127.0.0.1:1", NULL) == 2); /* nobody listens on port 1 */
  CHECK(env_case("/tmp/x.sock", "abc") == 2);
  CHECK(env_case("/tmp/x.sock", "65535") == 2);
}

/* TCP: the same session over 127.0.0.1 */
static void child_tcp(void) {
  if (ussr_init() != USSR_OK) exit(40);
  ussr_log("over tcp");
  ussr_yield();
  exit(41);
}

static void test_tcp(void) {
  FakeSim s;
  fake_listen(&s, 1);
  fake_fork(&s, -1, child_tcp);
  if (fake_accept(&s) == 0) {
    fake_expect_hello(&s, USSR_ANY_MODULE);
    fake_welcome(&s, USSR_PROTOCOL_VERSION, 2, 3, 1, 40, USSR_FAMILY_ATRON, 8, "m2", "");
    fake_tick(&s, 50, 0, NULL);
    fake_expect_log(&s, "over tcp");
    fake_expect_sleep(&s, 50, 0);
    fake_bye(&s);
    CHECK(fake_wait(&s, 3000) == 0);
  } else {
    ++fake_failures;
  }
  fake_close(&s);
}

/* random numbers: the same seed gives the same stream, another seed another one */
static void child_random(void) {
  if (ussr_init() != USSR_OK) exit(40);
  ussr_log_int("", (int32_t)ussr_random_u32());
  ussr_log_int("", (int32_t)ussr_random_below(1000000));
  ussr_yield();
  exit(41);
}

static void random_run(uint32_t seed, FakeFrame* f1, FakeFrame* f2) {
  FakeSim s;
  fake_listen(&s, 0);
  fake_fork(&s, 0, child_random);
  memset(f1, 0, sizeof *f1), memset(f2, 0, sizeof *f2);
  if (fake_accept(&s) == 0) {
    fake_expect_hello(&s, 0);
    fake_welcome(&s, USSR_PROTOCOL_VERSION, 0, 1, seed, 0, USSR_FAMILY_ATRON, 8, "m0", "");
    fake_tick(&s, 0, 0, NULL);
    CHECK(fake_recv(&s, f1, 3000) == 0 && f1->op == USSR_OP_LOG);
    CHECK(fake_recv(&s, f2, 3000) == 0 && f2->op == USSR_OP_LOG);
    fake_expect_sleep(&s, 0, 0);
    fake_bye(&s);
    CHECK(fake_wait(&s, 3000) == 0);
  } else {
    ++fake_failures;
  }
  fake_close(&s);
}

static void test_random(void) {
  FakeFrame a1, a2, b1, b2, c1, c2;
  random_run(42, &a1, &a2);
  random_run(42, &b1, &b2);
  random_run(43, &c1, &c2);
  CHECK(a1.size == b1.size && memcmp(a1.data, b1.data, a1.size) == 0);
  CHECK(a2.size == b2.size && memcmp(a2.data, b2.data, a2.size) == 0);
  CHECK(a1.size != c1.size || memcmp(a1.data, c1.data, a1.size) != 0);
}

int main(void) {
  test_text();
  test_session();
  test_faults();
  test_refuse();
  test_version();
  test_environment();
  test_tcp();
  test_random();
  if (fake_failures)
    fprintf(stderr, "%d check(s) failed\n", fake_failures);
  else
    printf("sdk: all checks passed\n");
  return fake_failures ? 1 : 0;
}
