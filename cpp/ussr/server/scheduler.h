// SPDX-License-Identifier: MIT
// Internal: who of the controllers gets a TICK at a control point, and what a SLEEP means. Plain
// state per module, no sockets, no processes, no world: the host asks the world through probes.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

namespace ussr {

/// What the wake rules ask about module m, only when the answer matters.
struct WakeProbes {
  std::function<bool(int)> has_packets = [](int) { return false; };  ///< packets wait for it
  std::function<bool(int)> idle = [](int) { return false; };         ///< no joint turns, no latch moves
  /// The host's last word before a tick (what arrived since the module's SLEEP); false if it cut
  /// the module off. Asked in module order, before the next module is judged.
  std::function<bool(int)> admit = [](int) { return true; };
};

/// The turn state of every module's controller.
class TurnScheduler {
 public:
  explicit TurnScheduler(int modules) : slots_(static_cast<size_t>(modules)) {}

  /// Module m's controller said hello: it is alive and due at the next control point.
  void connect(int m);
  /// Module m was sent its tick: its turn lasts until its SLEEP.
  void start_turn(int m);
  /// Module m ended its turn with SLEEP: it is due once the simulated time reaches wake_ms (at the
  /// next control point if that has passed), or earlier by flags (USSR_SLEEP_*).
  void sleep(int m, std::uint32_t wake_ms, std::uint8_t flags);
  /// Module m's controller is gone: it is never woken again.
  void stop(int m);

  bool alive(int m) const { return slots_[static_cast<size_t>(m)].alive; }
  /// A tick was sent to module m and its SLEEP has not come yet.
  bool in_turn(int m) const { return slots_[static_cast<size_t>(m)].in_turn; }
  /// Turns module m has ended with SLEEP.
  std::int64_t turns(int m) const { return slots_[static_cast<size_t>(m)].turns; }
  std::int64_t total_turns() const;

  /// The modules due at now_ms and admitted by the probes, in module order.
  std::vector<int> awake(std::uint32_t now_ms, const WakeProbes& probes) const;
  /// Physics steps of dt [s] from now [s] that can be taken at once, 1 to 20: none before until [s],
  /// the next packet delivery [s] (it may wake a module) or any module's wake time.
  int quiet_steps(double now, double dt, double until, double next_delivery) const;

 private:
  struct Slot {
    bool alive = false, in_turn = false;
    std::uint32_t wake_ms = 0;
    std::uint8_t flags = 0;
    std::int64_t turns = 0;
  };
  bool due(int m, std::uint32_t now_ms, const WakeProbes& probes) const;
  std::vector<Slot> slots_;
};

}  // namespace ussr
