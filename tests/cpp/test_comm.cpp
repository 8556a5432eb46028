// SPDX-License-Identifier: MIT
// The IR/radio model: who hears a packet, when, and what is dropped.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "ussr/comm.h"
#include "ussr/description.h"
#include "ussr/world.h"

using namespace ussr;

namespace {
// two latched neighbours, gravity off so nothing moves; the timings below are on a 5 ms step grid
Model pair_model(const std::string& comm = "") {
  return parse_description(
      "<ussr><world gravity=\"0\" dt=\"0.005\"/>" + comm +
      "<robot><module name=\"a\" cell=\"0 0 0\"/><module name=\"b\" cell=\"1 1 0\"/></robot></ussr>");
}
std::vector<std::uint8_t> bytes(size_t n) { return std::vector<std::uint8_t>(n, 0x5a); }
}  // namespace

TEST_CASE("an IR packet reaches only the facing connector, after its transmission time on the step grid") {
  World w(pair_model());
  REQUIRE(w.connections().size() == 1);
  Connection c = w.connections()[0];
  Comm comm(w, 1);
  // 20 bytes at 19200 baud, 10 bits a byte: 10.4 ms, so delivered at the end of the third 5 ms step
  REQUIRE(comm.send(c.module_a, c.connector_a, bytes(20)));
  CHECK(comm.next_delivery() == doctest::Approx(20 * 10 / 19200.0));
  for (int k = 0; k < 2; ++k) {
    w.step(1);
    comm.advance();
    CHECK_FALSE(comm.has_packets(c.module_b));
  }
  w.step(1);
  comm.advance();
  REQUIRE(comm.has_packets(c.module_b));
  std::vector<Packet> got = comm.take(c.module_b);
  REQUIRE(got.size() == 1);
  CHECK(got[0].channel == c.connector_b);
  CHECK(got[0].from == c.module_a);
  CHECK(got[0].data.size() == 20);
  CHECK(got[0].time == doctest::Approx(0.015));
  CHECK_FALSE(comm.has_packets(c.module_a));
  CHECK(comm.counters(c.module_a).sent == 1);
  CHECK(comm.counters(c.module_b).received == 1);
}

TEST_CASE("a connector facing nobody loses its packet, counted at the sender") {
  World w(pair_model());
  Connection c = w.connections()[0];
  Comm comm(w, 1);
  int other = (c.connector_a + 1) % 8;  // a neighbouring connector faces empty space
  REQUIRE(comm.send(c.module_a, other, bytes(3)));
  w.step(2);
  comm.advance();
  CHECK_FALSE(comm.has_packets(c.module_b));
  CHECK(comm.counters(c.module_a).dropped == 1);
}

TEST_CASE("the 128-byte transmit queue refuses what does not fit, and back-to-back packets serialise") {
  World w(pair_model());
  Connection c = w.connections()[0];
  Comm comm(w, 1);
  CHECK(comm.send(c.module_a, c.connector_a, bytes(100)));
  CHECK(comm.send(c.module_a, c.connector_a, bytes(28)));  // exactly 128 queued
  CHECK_FALSE(comm.send(c.module_a, c.connector_a, bytes(1)));
  CHECK(comm.counters(c.module_a).dropped == 1);
  // the second packet ends 128 bytes after the start: 66.7 ms
  w.step(13);  // 65 ms: only the first has arrived
  comm.advance();
  CHECK(comm.take(c.module_b).size() == 1);
  w.step(1);
  comm.advance();
  CHECK(comm.take(c.module_b).size() == 1);
  CHECK_THROWS_AS(comm.send(c.module_a, c.connector_a, bytes(129)), std::invalid_argument);
  CHECK_THROWS_AS(comm.send(c.module_a, 9, bytes(1)), std::out_of_range);
}

TEST_CASE("the receive buffer keeps 10 packets of a channel and drops the rest") {
  World w(pair_model());
  Comm comm(w, 1);
  for (int k = 0; k < 12; ++k) comm.broadcast(bytes(1));
  CHECK(comm.take(0).size() == 10);
  CHECK(comm.counters(0).dropped == 2);
  CHECK(comm.counters(0).received == 10);
}

TEST_CASE("radio reaches every other module, and a seeded loss drops about its probability") {
  World w(pair_model("<comm radio_loss=\"0.3\"/>"));
  Comm comm(w, 42);
  int got = 0;
  for (int k = 0; k < 2000; ++k) {
    REQUIRE(comm.send(0, kRadioChannel, bytes(1)));
    w.step(1);
    comm.advance();
    got += static_cast<int>(comm.take(1).size());
    CHECK_FALSE(comm.has_packets(0));
  }
  CHECK(got == doctest::Approx(1400).epsilon(0.05));
  CHECK(comm.counters(1).dropped == 2000 - got);
  // the same seed gives the same losses
  World w2(pair_model("<comm radio_loss=\"0.3\"/>"));
  Comm again(w2, 42);
  int got2 = 0;
  for (int k = 0; k < 2000; ++k) {
    again.send(0, kRadioChannel, bytes(1));
    w2.step(1);
    again.advance();
    got2 += static_cast<int>(again.take(1).size());
  }
  CHECK(got2 == got);
}

TEST_CASE("proximity sees the neighbour through the connecting face and nothing through an open one") {
  World w(pair_model());
  Connection c = w.connections()[0];
  double d = w.proximity(c.module_a, c.connector_a, 0.3);
  CHECK(d >= 0);
  CHECK(d < 0.05);  // the neighbour's hemisphere, a few cm out along the connector normal
  // a connector facing up and away from the neighbour sees nothing
  Eigen::Vector3d away = w.module_pose(c.module_a).pos - w.module_pose(c.module_b).pos;
  int best = -1;
  for (int k = 0; k < 8; ++k)
    if (w.connector_normal(c.module_a, k).z() > 0 &&
        (best < 0 || w.connector_normal(c.module_a, k).dot(away) > w.connector_normal(c.module_a, best).dot(away)))
      best = k;
  REQUIRE(best >= 0);
  CHECK(w.proximity(c.module_a, best, 0.3) < 0);
}
