// SPDX-License-Identifier: MIT
// The wake rules of the controller host, without sockets, processes or a world: who gets a TICK
// at a control point, what a SLEEP means, and how far the physics may run between control points.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "protocol.h"
#include "scheduler.h"

using namespace ussr;

namespace {
constexpr double kNever = std::numeric_limits<double>::infinity();  // no packet in flight

// modules 0..n-1 connected and asleep until wake_ms with flags
TurnScheduler asleep(int n, std::uint32_t wake_ms, std::uint8_t flags = 0) {
  TurnScheduler s(n);
  for (int m = 0; m < n; ++m) s.connect(m), s.start_turn(m), s.sleep(m, wake_ms, flags);
  return s;
}

WakeProbes all_true() {
  WakeProbes p;
  p.has_packets = [](int) { return true; };
  p.idle = [](int) { return true; };
  return p;
}
}  // namespace

TEST_CASE("a module without a controller is never woken and never holds the physics back") {
  TurnScheduler s(3);
  CHECK(s.awake(0, all_true()).empty());
  CHECK_FALSE(s.alive(1));
  CHECK(s.quiet_steps(0, 0.01, 10, kNever) == 20);
}

TEST_CASE("a controller that said hello is due at once; its SLEEP ends the turn until the wake time") {
  TurnScheduler s(1);
  s.connect(0);
  CHECK(s.awake(0, {}) == std::vector<int>{0});
  s.start_turn(0);
  CHECK(s.in_turn(0));
  s.sleep(0, 50, 0);
  CHECK_FALSE(s.in_turn(0));
  CHECK(s.turns(0) == 1);
  for (std::uint32_t now : {0u, 10u, 49u}) CHECK(s.awake(now, {}).empty());
  CHECK(s.awake(50, {}) == std::vector<int>{0});
  CHECK(s.awake(70, {}) == std::vector<int>{0});  // late control points wake it as well
}

TEST_CASE("a wake time that has passed, or is now, means the next control point: one step, then a tick") {
  for (std::uint32_t wake : {0u, 20u, 100u}) {
    TurnScheduler s = asleep(1, wake);
    CHECK(s.quiet_steps(0.1, 0.01, 10, kNever) == 1);
    CHECK(s.awake(110, {}) == std::vector<int>{0});
  }
}

TEST_CASE("wake on packet: before the deadline once a packet waits, and only with the flag") {
  WakeProbes packets;
  packets.has_packets = [](int m) { return m == 1; };
  CHECK(asleep(3, 1000, USSR_SLEEP_WAKE_ON_PACKET).awake(10, packets) == std::vector<int>{1});
  CHECK(asleep(3, 1000).awake(10, packets).empty());
  CHECK(asleep(3, 1000, USSR_SLEEP_WAKE_ON_IDLE).awake(10, packets).empty());
  // a packet in flight ends the stretch of quiet steps at its delivery: it may wake someone
  CHECK(asleep(3, 1000, USSR_SLEEP_WAKE_ON_PACKET).quiet_steps(0, 0.01, 10, 0.035) == 3);
}

TEST_CASE("wake on idle: before the deadline once the module is idle, checked at every step") {
  WakeProbes idle;
  idle.idle = [](int m) { return m == 2; };
  CHECK(asleep(3, 1000, USSR_SLEEP_WAKE_ON_IDLE).awake(10, idle) == std::vector<int>{2});
  CHECK(asleep(3, 1000).awake(10, idle).empty());
  CHECK(asleep(3, 1000, USSR_SLEEP_WAKE_ON_PACKET).awake(10, idle).empty());
  CHECK(asleep(3, 1000, USSR_SLEEP_WAKE_ON_IDLE).quiet_steps(0, 0.01, 10, kNever) == 1);
  CHECK(asleep(3, 1000, USSR_SLEEP_WAKE_ON_PACKET | USSR_SLEEP_WAKE_ON_IDLE).awake(10, idle) == std::vector<int>{2});
}

TEST_CASE("the world is asked only when the answer matters") {
  int asked = 0;
  WakeProbes counting;
  counting.has_packets = [&](int) { return ++asked, false; };
  counting.idle = [&](int) { return ++asked, false; };
  asleep(4, 1000).awake(10, counting);                                                    // no flags
  asleep(4, 5, USSR_SLEEP_WAKE_ON_PACKET | USSR_SLEEP_WAKE_ON_IDLE).awake(10, counting);  // due anyway
  CHECK(asked == 0);
  asleep(4, 1000, USSR_SLEEP_WAKE_ON_PACKET | USSR_SLEEP_WAKE_ON_IDLE).awake(10, counting);
  CHECK(asked == 8);
}

TEST_CASE("a module whose controller is gone is never woken, whatever it asked for") {
  TurnScheduler s = asleep(2, 0, USSR_SLEEP_WAKE_ON_PACKET | USSR_SLEEP_WAKE_ON_IDLE);
  s.stop(0);
  CHECK(s.awake(1000, all_true()) == std::vector<int>{1});
  CHECK_FALSE(s.alive(0));
  // cut off during its turn: the turn is over too
  s.start_turn(1);
  s.stop(1);
  CHECK_FALSE(s.in_turn(1));
  CHECK(s.awake(1000, all_true()).empty());
  // neither holds the physics back any more
  CHECK(s.quiet_steps(0, 0.01, 10, kNever) == 20);
  CHECK(s.turns(0) == 1);  // the turns it took are kept
}

TEST_CASE("modules are woken in module order; the host's last check is asked in that order, only of due ones") {
  TurnScheduler s = asleep(5, 1000);
  for (int m : {4, 1, 3}) s.sleep(m, 10, 0);
  std::vector<int> asked;
  WakeProbes p;
  p.admit = [&](int m) {
    asked.push_back(m);
    if (m != 3) return true;
    s.stop(m);  // what it sent after its SLEEP cut it off
    return false;
  };
  CHECK(s.awake(10, p) == std::vector<int>{1, 4});
  CHECK(asked == std::vector<int>{1, 3, 4});
  CHECK_FALSE(s.alive(3));
}

TEST_CASE("quiet steps: as many as can be taken before anyone can become due, 1 to 20") {
  CHECK(asleep(1, 50).quiet_steps(0, 0.01, 10, kNever) == 4);  // up to 40 ms, then 50 alone
  CHECK(asleep(1, 50).quiet_steps(0.04, 0.01, 10, kNever) == 1);
  CHECK(asleep(1, 50).quiet_steps(0, 0.005, 10, kNever) == 9);      // up to 45 ms on a 5 ms grid
  CHECK(asleep(1, 60000).quiet_steps(0, 0.01, 10, kNever) == 20);   // a controller dying asleep is seen in 20 steps
  CHECK(asleep(1, 60000).quiet_steps(0, 0.01, 0.03, kNever) == 3);  // the end of the run
  CHECK(asleep(1, 60000).quiet_steps(0, 0.01, 0, kNever) == 1);     // never fewer than one
  CHECK(asleep(2, 60000).quiet_steps(0, 0.01, 10, 0.025) == 2);     // a packet delivery
  TurnScheduler two = asleep(2, 60000);
  two.sleep(1, 30, 0);
  CHECK(two.quiet_steps(0, 0.01, 10, kNever) == 2);  // the earliest wake time of all
}

TEST_CASE("stepping by quiet steps lands on every wake time exactly, on the step grid") {
  // module 0 sleeps 70 ms at a time, module 1 25 ms: each wakes at the first step at or after its
  // wake time, whatever the stretches of quiet steps in between
  for (double dt : {0.01, 0.005}) {
    TurnScheduler s(2);
    s.connect(0), s.connect(1);
    std::vector<std::uint32_t> woke[2];
    std::int64_t steps = 0;
    while (steps * dt < 0.3 - 0.25 * dt) {
      const double now = static_cast<double>(steps) * dt;
      const auto now_ms = static_cast<std::uint32_t>(std::llround(now * 1000.0));
      for (int m : s.awake(now_ms, {})) {
        woke[m].push_back(now_ms);
        s.start_turn(m), s.sleep(m, now_ms + (m == 0 ? 70 : 25), 0);
      }
      steps += s.quiet_steps(now, dt, 0.3 - 0.25 * dt, kNever);
    }
    const std::uint32_t late = dt == 0.01 ? 30 : 25;  // 25 ms is not on the 10 ms grid: 30
    CHECK(woke[0] == std::vector<std::uint32_t>{0, 70, 140, 210, 280});
    CHECK(woke[1].size() == (dt == 0.01 ? 10u : 12u));
    CHECK(woke[1][1] == late);
    CHECK(s.turns(0) == 5);
    CHECK(s.total_turns() == 5 + static_cast<std::int64_t>(woke[1].size()));
  }
}
