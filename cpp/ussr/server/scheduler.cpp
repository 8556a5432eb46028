// SPDX-License-Identifier: MIT
// The wake rules. A module is judged only at a control point, between physics steps, so a run
// does not depend on when a controller's bytes happen to arrive.
#include "scheduler.h"

#include <algorithm>
#include <cmath>

#include "protocol.h"

namespace ussr {

void TurnScheduler::connect(int m) {
  Slot& s = slots_[static_cast<size_t>(m)];
  s.alive = true, s.wake_ms = 0;
}

void TurnScheduler::start_turn(int m) { slots_[static_cast<size_t>(m)].in_turn = true; }

void TurnScheduler::sleep(int m, std::uint32_t wake_ms, std::uint8_t flags) {
  Slot& s = slots_[static_cast<size_t>(m)];
  s.wake_ms = wake_ms, s.flags = flags, s.in_turn = false;
  ++s.turns;
}

void TurnScheduler::stop(int m) {
  Slot& s = slots_[static_cast<size_t>(m)];
  s.alive = false, s.in_turn = false;
}

std::int64_t TurnScheduler::total_turns() const {
  std::int64_t n = 0;
  for (const Slot& s : slots_) n += s.turns;
  return n;
}

// the cheap tests first: idleness asks the world about every joint and connector
bool TurnScheduler::due(int m, std::uint32_t now_ms, const WakeProbes& probes) const {
  const Slot& s = slots_[static_cast<size_t>(m)];
  if (!s.alive) return false;
  if (s.wake_ms <= now_ms) return true;
  if ((s.flags & USSR_SLEEP_WAKE_ON_PACKET) && probes.has_packets(m)) return true;
  return (s.flags & USSR_SLEEP_WAKE_ON_IDLE) && probes.idle(m);
}

std::vector<int> TurnScheduler::awake(std::uint32_t now_ms, const WakeProbes& probes) const {
  std::vector<int> out;
  for (int m = 0; m < static_cast<int>(slots_.size()); ++m)
    if (due(m, now_ms, probes) && probes.admit(m)) out.push_back(m);
  return out;
}

int TurnScheduler::quiet_steps(double now, double dt, double until, double next_delivery) const {
  for (const Slot& s : slots_) {
    if (!s.alive) continue;
    if (s.flags & USSR_SLEEP_WAKE_ON_IDLE) return 1;  // idleness is checked every step
    // the time [s] from which now_ms, rounded to the millisecond, has reached wake_ms
    until = std::min(until, (static_cast<double>(s.wake_ms) - 0.5) / 1000.0);
  }
  until = std::min(until, next_delivery);
  const double k = std::floor((until - now) / dt + 1e-6);
  // at most 20 steps, so a controller that dies while asleep is noticed within 20 steps
  return k < 1 ? 1 : static_cast<int>(std::min(k, 20.0));
}

}  // namespace ussr
