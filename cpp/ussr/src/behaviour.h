// SPDX-License-Identifier: MIT
// Internal: built-in module behaviours, a stand-in for controller processes.
#pragma once
#include <string>

namespace ussr {

/// A parsed behaviour spec: "spin SPEED", "sweep AMPLITUDE_DEG PERIOD_S", "stop" or "".
struct Behaviour {
  enum class Kind { none, spin, sweep, stop } kind = Kind::none;
  double a = 0, b = 0;  // spin: speed fraction; sweep: amplitude [rad], period [s]
  long phase = -1;      // sweep: index of the half period last commanded
};

/// Parse a spec; throws std::invalid_argument naming the problem and the known behaviours.
Behaviour parse_behaviour(const std::string& spec);

}  // namespace ussr
