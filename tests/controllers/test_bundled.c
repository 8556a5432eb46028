/* SPDX-License-Identifier: MIT */
/* Host tests of the bundled controllers (argv[1]: their directory) against the fake simulator:
 * the frames of their first turns, and how the fault controllers (argv[2]: the directory of the
 * test build of tests/controllers/faulty) misbehave. */
#define _POSIX_C_SOURCE 200809L

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fake_sim.h"
#include "ussr/ussr.h"

#define PI_F 3.14159265f

static const char* bin_dir = ".";
static const char* faulty_dir = ".";

/* start controller name of dir as module id of count with args; 0 once WELCOME and the first tick
 * went */
static int start_in(const char* dir, FakeSim* s, const char* name, uint16_t id, uint16_t count, const char* args,
                    const FakeAtron* a) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  fake_listen(s, 0);
  fake_exec(s, id, path);
  if (fake_accept(s) != 0 || fake_expect_hello(s, id) != 0) {
    fprintf(stderr, "%s: no session\n", name);
    ++fake_failures;
    return -1;
  }
  fake_welcome(s, USSR_PROTOCOL_VERSION, id, count, 99, 0, USSR_FAMILY_ATRON, 8, name, args);
  fake_tick(s, 0, 0, a);
  return 0;
}

/* a bundled controller */
static int start(FakeSim* s, const char* name, uint16_t id, uint16_t count, const char* args, const FakeAtron* a) {
  return start_in(bin_dir, s, name, id, count, args, a);
}

/* end the run with BYE; the controller must exit with 0 */
static void finish(FakeSim* s, const char* name) {
  int code;
  fake_bye(s);
  code = fake_wait(s, 3000);
  if (code != 0) fprintf(stderr, "%s: exit code %d after BYE, expected 0\n", name, code);
  CHECK(code == 0);
  fake_close(s);
}

static void expect_u8(FakeSim* s, uint8_t op, uint8_t v, const char* what) { fake_expect(s, op, &v, 1, what); }

static void test_car(void) {
  FakeSim s;
  uint8_t p[8];
  UssrCursor c = ussr_cursor(p, sizeof p);
  ussr_put_u8(&c, 0);
  ussr_put_f32(&c, 0.5f);
  /* a wheel: hold, wait start_ms, spin, then long delays */
  if (start(&s, "car", 1, 5, "speed=0.5 start_ms=200", NULL) == 0) {
    expect_u8(&s, USSR_OP_STOP, 0, "STOP(0)");
    fake_expect_sleep(&s, 200, 0);
    fake_tick(&s, 200, 0, NULL);
    fake_expect(&s, USSR_OP_ROTATE_CONTINUOUS, p, c.pos, "ROTATE_CONTINUOUS(0, 0.5)");
    fake_expect_sleep(&s, 1200, 0);
    fake_tick(&s, 1200, 0, NULL);
    fake_expect_sleep(&s, 2200, 0);
    finish(&s, "car");
  }
  /* a wheel from the start: spin at once */
  if (start(&s, "car", 3, 5, "", NULL) == 0) {
    UssrCursor full = ussr_cursor(p, sizeof p);
    ussr_put_u8(&full, 0);
    ussr_put_f32(&full, 1.0f);
    fake_expect(&s, USSR_OP_ROTATE_CONTINUOUS, p, full.pos, "ROTATE_CONTINUOUS(0, 1)");
    fake_expect_sleep(&s, 1000, 0);
    finish(&s, "car");
  }
  /* not a wheel: hold only */
  if (start(&s, "car", 0, 5, "speed=0", NULL) == 0) {
    expect_u8(&s, USSR_OP_STOP, 0, "STOP(0)");
    fake_expect_sleep(&s, 1000, 0);
    fake_tick(&s, 1000, 0, NULL);
    fake_expect_sleep(&s, 2000, 0);
    finish(&s, "car");
  }
}

static void test_walker(void) {
  FakeSim s;
  FakeAtron a;
  memset(&a, 0, sizeof a);
  /* right: hold home, then half turn, half turn, both negative, then the rest of the period */
  if (start(&s, "walker", 2, 4, "action=right period_ms=7000", &a) == 0) {
    fake_expect_rotate_to(&s, 0.0f, 0);
    fake_expect_rotate_to(&s, PI_F, -1);
    fake_expect_sleep(&s, 7000, USSR_SLEEP_WAKE_ON_IDLE);
    a.flags = USSR_ATRON_ROTATING, a.angle = -1.0f;
    fake_tick(&s, 100, 0, &a);
    fake_expect_sleep(&s, 7000, USSR_SLEEP_WAKE_ON_IDLE);
    a.flags = 0, a.angle = PI_F;
    fake_tick(&s, 800, 0, &a);
    fake_expect_rotate_to(&s, 0.0f, -1);
    fake_expect_sleep(&s, 7000, USSR_SLEEP_WAKE_ON_IDLE);
    a.flags = 0, a.angle = 0.0f;
    fake_tick(&s, 1600, 0, &a);
    fake_expect_sleep(&s, 7000, 0);
    fake_tick(&s, 7000, 0, &a);
    fake_expect_rotate_to(&s, PI_F, -1); /* the next period */
    fake_expect_sleep(&s, 14000, USSR_SLEEP_WAKE_ON_IDLE);
    finish(&s, "walker");
  }
  /* left from a home of 90 degrees: through 270 (= -90) and back, positive */
  a.angle = PI_F / 2;
  if (start(&s, "walker", 2, 4, "action=left period_ms=5000", &a) == 0) {
    fake_expect_rotate_to(&s, PI_F / 2, 0);
    fake_expect_rotate_to(&s, -PI_F / 2, 1);
    fake_expect_sleep(&s, 5000, USSR_SLEEP_WAKE_ON_IDLE);
    finish(&s, "walker");
  }
  /* a turn slower than the period: cut at the period's end (logged), the next starts on time */
  a.angle = 0.0f;
  if (start(&s, "walker", 2, 4, "action=right period_ms=1000", &a) == 0) {
    fake_expect_rotate_to(&s, 0.0f, 0);
    fake_expect_rotate_to(&s, PI_F, -1);
    fake_expect_sleep(&s, 1000, USSR_SLEEP_WAKE_ON_IDLE);
    a.flags = USSR_ATRON_ROTATING, a.angle = -2.0f;
    fake_tick(&s, 1000, 0, &a);
    fake_expect_log(&s, "walker: a full turn takes longer than the period; starting the next one on time");
    fake_expect_sleep(&s, 1000, 0);
    fake_tick(&s, 1005, 0, &a);
    fake_expect_rotate_to(&s, PI_F, -1);
    fake_expect_sleep(&s, 2000, USSR_SLEEP_WAKE_ON_IDLE);
    finish(&s, "walker");
  }
  /* home: hold and sleep the period */
  a.angle = 0.0f;
  if (start(&s, "walker", 2, 4, "action=home", &a) == 0) {
    fake_expect_rotate_to(&s, 0.0f, 0);
    fake_expect_sleep(&s, 7000, 0);
    fake_tick(&s, 7000, 0, &a);
    fake_expect_sleep(&s, 14000, 0);
    finish(&s, "walker");
  }
}

static void test_snake(void) {
  FakeSim s;
  FakeAtron a;
  const uint8_t token0[] = {0, 4, 'T', 0, 0, 0}, token1[] = {0, 4, 'T', 1, 0, 0};
  const uint8_t forward[] = {0, 4, 'T', 7, 0, 1};
  const uint8_t in7[] = {'T', 7, 0, 0}, in_last[] = {'T', 8, 0, 2};
  memset(&a, 0, sizeof a);
  /* the head: a token on each channel with a neighbour, every period */
  a.nearby = 0x01;
  if (start(&s, "snake", 0, 3, "head=1 period_ms=500", &a) == 0) {
    fake_expect(&s, USSR_OP_SEND, token0, sizeof token0, "SEND(0, token 0)");
    fake_expect_log(&s, "head sent seq=0 mask=0x01");
    fake_expect_sleep(&s, 500, USSR_SLEEP_WAKE_ON_PACKET);
    fake_tick(&s, 500, 0, &a);
    fake_expect(&s, USSR_OP_SEND, token1, sizeof token1, "SEND(0, token 1)");
    fake_expect_log(&s, "head sent seq=1 mask=0x01");
    fake_expect_sleep(&s, 1000, USSR_SLEEP_WAKE_ON_PACKET);
    finish(&s, "snake");
  }
  /* a middle module: log, forward on the other channels with a neighbour, sleep on */
  a.nearby = 0x01, a.connected = 0x10;
  if (start(&s, "snake", 1, 3, "", &a) == 0) {
    fake_expect_sleep(&s, USSR_FOREVER, USSR_SLEEP_WAKE_ON_PACKET);
    fake_tick(&s, 50, 1, &a);
    fake_packet(&s, 4, in7, sizeof in7);
    fake_expect_log(&s, "token seq=7 hop=0 channel=4 t=50");
    fake_expect(&s, USSR_OP_SEND, forward, sizeof forward, "SEND(0, token 7 hop 1)");
    fake_expect_sleep(&s, USSR_FOREVER, USSR_SLEEP_WAKE_ON_PACKET);
    /* hop 2 of 3 modules: logged, not forwarded */
    fake_tick(&s, 60, 1, &a);
    fake_packet(&s, 4, in_last, sizeof in_last);
    fake_expect_log(&s, "token seq=8 hop=2 channel=4 t=60");
    fake_expect_sleep(&s, USSR_FOREVER, USSR_SLEEP_WAKE_ON_PACKET);
    finish(&s, "snake");
  }
}

static void test_idle(void) {
  FakeSim s;
  if (start(&s, "idle", 0, 1, "", NULL) == 0) {
    fake_expect_sleep(&s, 60000, 0);
    finish(&s, "idle");
  }
}

/* the fault controllers: reach after_ms, then misbehave */
static int start_fault(FakeSim* s, const char* name, const char* args) {
  if (start_in(faulty_dir, s, name, 0, 1, args, NULL) != 0) return -1;
  fake_expect_sleep(s, 100, 0);
  fake_tick(s, 100, 0, NULL);
  return 0;
}

static void test_faults(void) {
  FakeSim s;
  FakeFrame f;
  uint8_t raw[80];
  int code;
  /* crash: SIGSEGV */
  if (start_fault(&s, "crash", "after_ms=100") == 0) {
    CHECK(fake_recv(&s, &f, 3000) == -1);
    code = fake_wait(&s, 3000);
    CHECK(code == 128 + SIGSEGV);
    fake_close(&s);
  }
  /* hang: silence, and no exit */
  if (start_fault(&s, "hang", "after_ms=100") == 0) {
    CHECK(fake_recv(&s, &f, 300) == -1);
    CHECK(fake_wait(&s, 200) == -1); /* killed */
    fake_close(&s);
  }
  /* garbage, each mode; the controller leaves when we hang up */
  if (start_fault(&s, "garbage", "after_ms=100 mode=oversize") == 0) {
    CHECK(fake_recv_raw(&s, raw, 2, 3000) == 2 && raw[0] == 0xff && raw[1] == 0xff);
    fake_hangup(&s);
    CHECK(fake_wait(&s, 3000) == 0);
    fake_close(&s);
  }
  if (start_fault(&s, "garbage", "after_ms=100 mode=truncated") == 0) {
    CHECK(fake_recv_raw(&s, raw, 80, 300) == 7 && raw[0] == 40 && raw[1] == 0 && raw[2] == USSR_OP_SEND);
    fake_hangup(&s);
    CHECK(fake_wait(&s, 3000) == 0);
    fake_close(&s);
  }
  if (start_fault(&s, "garbage", "after_ms=100 mode=badop") == 0) {
    CHECK(fake_recv(&s, &f, 3000) == 0 && f.op == 0x7f);
    fake_hangup(&s);
    CHECK(fake_wait(&s, 3000) == 0);
    fake_close(&s);
  }
  if (start_fault(&s, "garbage", "after_ms=100 mode=random") == 0) {
    CHECK(fake_recv_raw(&s, raw, 80, 300) == 64);
    fake_hangup(&s);
    CHECK(fake_wait(&s, 3000) == 0);
    fake_close(&s);
  }
}

int main(int argc, char** argv) {
  if (argc > 1) bin_dir = argv[1];
  if (argc > 2) faulty_dir = argv[2];
  test_car();
  test_walker();
  test_snake();
  test_idle();
  test_faults();
  if (fake_failures)
    fprintf(stderr, "%d check(s) failed\n", fake_failures);
  else
    printf("bundled controllers: all checks passed\n");
  return fake_failures ? 1 : 0;
}
