// SPDX-License-Identifier: MIT
// The IR/radio model of comm.h: serial transmission time from the bit rate, delivery at the end of
// transmission to whoever is then in reach, seeded loss at the receiver.
#include "ussr/comm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "ussr/error.h"

namespace ussr {

namespace {
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
}  // namespace

Comm::Comm(const World& world, std::uint64_t seed)
    : world_(world), config_(world.model().params.comm), rng_(seed ^ 0x636f6d6d73656564ull) {
  const Model& model = world.model();
  nodes_.resize(world.num_modules());
  for (int m = 0; m < world.num_modules(); ++m) {
    Node& node = nodes_[m];
    node.ir.resize(world.num_connectors(m));
    const std::vector<double>& loss = model.modules[m].ir_loss;
    for (size_t c = 0; c < node.ir.size(); ++c)
      node.ir[c].loss = loss.empty() ? config_.ir_loss : (loss.size() == 1 ? loss[0] : loss[c]);
    node.radio.loss = config_.radio_loss;
  }
}

Comm::Channel& Comm::channel(int m, int c) {
  USSR_CHECK_INDEX(m, static_cast<int>(nodes_.size()), "module");
  if (c == kRadioChannel) return nodes_[m].radio;
  USSR_CHECK_INDEX(c, static_cast<int>(nodes_[m].ir.size()), "channel");
  return nodes_[m].ir[c];
}

double Comm::uniform() { return static_cast<double>(splitmix(rng_) >> 11) * 0x1.0p-53; }

bool Comm::send(int m, int c, const std::vector<std::uint8_t>& data) {
  USSR_THROW_UNLESS(!data.empty() && data.size() <= static_cast<size_t>(kMaxPacket), "packet size must be in [1, ",
                    kMaxPacket, "] bytes, got ", data.size());
  Channel& ch = channel(m, c);
  Node& node = nodes_[m];
  const int size = static_cast<int>(data.size());
  if ((c == kRadioChannel && !config_.radio) || ch.tx_bytes + size > config_.tx_queue_bytes) {
    ++node.counters.dropped;
    return false;
  }
  // serial line: the packet starts when the previous one has left, and takes size * bits / baud
  const double start = std::max(world_.time(), ch.free_at);
  ch.free_at = start + size * config_.bits_per_byte / config_.baud;
  ch.tx.push_back(Queued{data, ch.free_at});
  ch.tx_bytes += size;
  ++node.counters.sent;
  return true;
}

void Comm::broadcast(const std::vector<std::uint8_t>& data) {
  USSR_THROW_UNLESS(!data.empty() && data.size() <= static_cast<size_t>(kMaxPacket), "packet size must be in [1, ",
                    kMaxPacket, "] bytes, got ", data.size());
  for (int m = 0; m < static_cast<int>(nodes_.size()); ++m) receive(m, kRadioChannel, -1, data);
}

void Comm::send_to(int m, const std::vector<std::uint8_t>& data) {
  USSR_THROW_UNLESS(!data.empty() && data.size() <= static_cast<size_t>(kMaxPacket), "packet size must be in [1, ",
                    kMaxPacket, "] bytes, got ", data.size());
  USSR_CHECK_INDEX(m, static_cast<int>(nodes_.size()), "module");
  receive(m, kRadioChannel, -1, data);
}

double Comm::next_delivery() const {
  double t = std::numeric_limits<double>::infinity();
  for (const Node& node : nodes_) {
    for (const Channel& ch : node.ir)
      if (!ch.tx.empty()) t = std::min(t, ch.tx.front().end);
    if (!node.radio.tx.empty()) t = std::min(t, node.radio.tx.front().end);
  }
  return t;
}

void Comm::advance() {
  const double now = world_.time() + 1e-9;
  if (!(next_delivery() <= now)) return;
  // everything that has finished, in order of end time, then module, then channel
  std::vector<std::tuple<double, int, int>> done;
  for (int m = 0; m < static_cast<int>(nodes_.size()); ++m) {
    auto collect = [&](const Channel& ch, int c) {
      for (const Queued& q : ch.tx)
        if (q.end <= now) done.emplace_back(q.end, m, c);
    };
    for (int c = 0; c < static_cast<int>(nodes_[m].ir.size()); ++c) collect(nodes_[m].ir[c], c);
    collect(nodes_[m].radio, kRadioChannel);
  }
  std::sort(done.begin(), done.end());
  for (const auto& [end, m, c] : done) {
    Channel& ch = channel(m, c);
    Queued q = std::move(ch.tx.front());
    ch.tx.pop_front();
    ch.tx_bytes -= static_cast<int>(q.data.size());
    deliver(m, c, q.data);
  }
}

void Comm::deliver(int from, int c, const std::vector<std::uint8_t>& data) {
  if (c == kRadioChannel) {
    for (int m = 0; m < static_cast<int>(nodes_.size()); ++m)
      if (m != from) receive(m, kRadioChannel, from, data);
    return;
  }
  // IR: every connector of another module within range whose normal faces this one within the cone
  const Eigen::Vector3d p = world_.connector_position(from, c), n = world_.connector_normal(from, c);
  const double cos_half = std::cos(config_.ir_cone_deg * M_PI / 360.0);
  bool heard = false;
  for (int m = 0; m < static_cast<int>(nodes_.size()); ++m) {
    if (m == from) continue;
    for (int k = 0; k < static_cast<int>(nodes_[m].ir.size()); ++k) {
      if ((world_.connector_position(m, k) - p).norm() > config_.ir_range) continue;
      if (-n.dot(world_.connector_normal(m, k)) < cos_half) continue;
      receive(m, k, from, data);
      heard = true;
    }
  }
  if (!heard) ++nodes_[from].counters.dropped;
}

void Comm::receive(int m, int c, int from, const std::vector<std::uint8_t>& data) {
  Node& node = nodes_[m];
  Channel& ch = channel(m, c);
  // the loss draw happens for every arrival, so the random sequence does not depend on buffer state
  const bool lost = ch.loss > 0 && uniform() < ch.loss;
  if (lost || ch.rx_count >= config_.rx_packets) {
    ++node.counters.dropped;
    return;
  }
  node.inbox.push_back(Packet{c, from, world_.time(), data});
  ++ch.rx_count;
  ++node.counters.received;
}

bool Comm::has_packets(int m) const { return !nodes_.at(m).inbox.empty(); }

std::vector<Packet> Comm::take(int m) {
  USSR_CHECK_INDEX(m, static_cast<int>(nodes_.size()), "module");
  Node& node = nodes_[m];
  std::vector<Packet> out(std::make_move_iterator(node.inbox.begin()), std::make_move_iterator(node.inbox.end()));
  node.inbox.clear();
  for (Channel& ch : node.ir) ch.rx_count = 0;
  node.radio.rx_count = 0;
  return out;
}

void Comm::clear(int m) {
  USSR_CHECK_INDEX(m, static_cast<int>(nodes_.size()), "module");
  Node& node = nodes_[m];
  node.inbox.clear();
  for (Channel& ch : node.ir) ch.tx.clear(), ch.tx_bytes = 0, ch.rx_count = 0;
  node.radio.tx.clear(), node.radio.tx_bytes = 0, node.radio.rx_count = 0;
}

const CommCounters& Comm::counters(int m) const { return nodes_.at(m).counters; }

}  // namespace ussr
