// SPDX-License-Identifier: MIT
// The communication model: one IR channel per connector (facing connector only, range and cone,
// serial bit rate, bounded queues) and a broadcast radio. Independent of controllers and sockets.
#pragma once
#include <cstdint>
#include <deque>
#include <vector>

#include "ussr/world.h"

namespace ussr {

/// Channel number of the radio (IR channels are connector indices).
constexpr int kRadioChannel = 255;
/// Largest packet payload [bytes].
constexpr int kMaxPacket = 128;

/// A packet waiting in a receive buffer.
struct Packet {
  int channel = 0;  ///< Receiving connector, or kRadioChannel.
  int from = -1;    ///< Sending module, -1 for the supervisor.
  double time = 0;  ///< Arrival time [s].
  std::vector<std::uint8_t> data;
};

/// Per-module packet counters since reset.
struct CommCounters {
  std::int64_t sent = 0;      ///< Packets accepted into a transmit queue.
  std::int64_t received = 0;  ///< Packets placed in a receive buffer.
  std::int64_t dropped = 0;   ///< Packets lost here: queue full, nobody in reach, random loss, receive buffer full.
};

/// The IR and radio channels of every module of a world.
class Comm {
 public:
  /// Channels for the world's modules, with the model's CommConfig; loss draws use this seed.
  Comm(const World& world, std::uint64_t seed);

  /// Queue a packet on a channel of module m at the current time; false (and counted dropped) if
  /// the queue is full or the channel has no transmitter. Throws on a bad size or channel.
  bool send(int m, int channel, const std::vector<std::uint8_t>& data);
  /// Put a supervisor radio packet in every module's radio receive buffer now.
  void broadcast(const std::vector<std::uint8_t>& data);
  /// Put a supervisor radio packet in module m's radio receive buffer now.
  void send_to(int m, const std::vector<std::uint8_t>& data);
  /// Deliver every packet whose transmission has ended by the world's current time.
  void advance();
  /// Time the next queued packet finishes transmitting [s], or infinity.
  double next_delivery() const;
  /// True if module m has packets waiting.
  bool has_packets(int m) const;
  /// Remove and return module m's waiting packets, in arrival order.
  std::vector<Packet> take(int m);
  /// Drop everything queued for or by module m (its controller is gone).
  void clear(int m);
  /// Counters of module m.
  const CommCounters& counters(int m) const;

 private:
  struct Queued {
    std::vector<std::uint8_t> data;
    double end = 0;  // transmission end [s]
  };
  struct Channel {
    std::deque<Queued> tx;
    int tx_bytes = 0;
    double free_at = 0;  // end of the last queued transmission [s]
    int rx_count = 0;    // packets of this channel in the inbox
    double loss = 0;     // receive loss probability
  };
  struct Node {
    std::vector<Channel> ir;
    Channel radio;
    std::deque<Packet> inbox;  // every channel, in arrival order
    CommCounters counters;
  };
  Channel& channel(int m, int c);
  void deliver(int from, int channel, const std::vector<std::uint8_t>& data);
  void receive(int m, int channel, int from, const std::vector<std::uint8_t>& data);
  double uniform();

  const World& world_;
  CommConfig config_;
  std::vector<Node> nodes_;
  std::uint64_t rng_;
};

}  // namespace ussr
