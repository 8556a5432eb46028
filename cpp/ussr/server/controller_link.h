// SPDX-License-Identifier: MIT
// Internal: one controller's link: its socket, the bytes read and not yet parsed, and the commands
// of its turn, decoded and checked against its module.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "protocol.h"
#include "ussr/host.h"

namespace ussr {

/// One decoded controller command, applied after every awake controller has answered.
struct Command {
  UssrMessage msg{};                ///< the decoded frame (its byte strings point into the input: use bytes)
  std::vector<std::uint8_t> bytes;  ///< SEND payload or LOG text, copied out of the input
};

/// What a controller's bytes have come to so far.
struct Reading {
  enum Kind { more, slept, fault } kind = more;  ///< more: nothing that ends or breaks the turn yet
  std::uint32_t wake_ms = 0;                     ///< slept: the SLEEP's wake time
  std::uint8_t flags = 0;                        ///< slept: the SLEEP's USSR_SLEEP_* flags
  HostEventKind cut = HostEventKind::protocol;   ///< fault: how the controller is cut off
  std::string reason;                            ///< fault: why
};

/// A connected socket (non-blocking), closed with its ControllerLink.
class ControllerLink {
 public:
  ControllerLink() = default;
  explicit ControllerLink(int fd) : fd_(fd) {}
  ControllerLink(ControllerLink&& o) noexcept;
  ControllerLink& operator=(ControllerLink&& o) noexcept;
  ControllerLink(const ControllerLink&) = delete;
  ControllerLink& operator=(const ControllerLink&) = delete;
  ~ControllerLink() { close(); }

  int fd() const { return fd_; }
  void close();
  /// Read what is available into the input: bytes read, 0 at end of stream, -1 if nothing yet, -2 on error.
  long read();
  const std::vector<std::uint8_t>& input() const { return in_; }
  /// Drop the first n bytes of the input (the HELLO, once answered).
  void consume(size_t n);
  /// Write all bytes within timeout [s]: empty string on success, else the reason.
  std::string write(const std::uint8_t* data, size_t n, double timeout) const;

  /// A tick was sent: the turn's commands and frame count start afresh.
  void start_turn();
  /// During a turn: read, then parse complete frames up to the turn's SLEEP, checking commands
  /// against a module of joints and connectors. Bytes after the SLEEP stay in the input.
  Reading pump(int joints, int connectors);
  /// Before a tick: bytes sent since the SLEEP, or the link closing, are a fault. Judged at this
  /// fixed point of simulated time, whenever the bytes happened to arrive.
  Reading boundary();
  /// Bytes of an incomplete frame wait in the input.
  bool partial() const { return !in_.empty(); }
  /// The commands of the turn for the world, moved out.
  std::vector<Command> take_commands() { return std::exchange(commands_, {}); }
  /// The optional sensors (USSR_SENSE_*) the controller last asked for.
  std::uint8_t sense() const { return sense_; }

 private:
  Reading parse(int joints, int connectors);
  int fd_ = -1;
  std::vector<std::uint8_t> in_;
  std::vector<Command> commands_;
  std::int64_t frames_ = 0;  // frames of this turn
  std::uint8_t sense_ = 0;
};

}  // namespace ussr
