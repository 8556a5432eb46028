// SPDX-License-Identifier: MIT
#include "behaviour.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "ussr/error.h"

namespace ussr {

Behaviour parse_behaviour(const std::string& spec) {
  std::istringstream in(spec);
  std::string name;
  Behaviour b;
  if (!(in >> name)) return b;
  std::vector<double> args;
  for (std::string tok; in >> tok;) {
    try {
      size_t used = 0;
      args.push_back(std::stod(tok, &used));
      if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::exception&) {
      throw std::invalid_argument(cat("behaviour '", spec, "': '", tok, "' is not a number"));
    }
  }
  auto need = [&](size_t n, const char* usage) {
    if (args.size() != n) throw std::invalid_argument(cat("behaviour '", spec, "': expected '", usage, "'"));
  };
  if (name == "spin") {
    need(1, "spin SPEED (fraction of max speed, -1..1)");
    USSR_THROW_UNLESS(std::abs(args[0]) <= 1.0, "behaviour '", spec, "': speed must be in [-1, 1]");
    b.kind = Behaviour::Kind::spin, b.a = args[0];
  } else if (name == "sweep") {
    need(2, "sweep AMPLITUDE_DEG PERIOD_S");
    USSR_THROW_UNLESS(args[1] > 0, "behaviour '", spec, "': period must be positive");
    b.kind = Behaviour::Kind::sweep, b.a = args[0] * M_PI / 180.0, b.b = args[1];
  } else if (name == "stop") {
    need(0, "stop");
    b.kind = Behaviour::Kind::stop;
  } else {
    throw std::invalid_argument(
        cat("unknown behaviour '", name, "'; known: spin SPEED, sweep AMPLITUDE_DEG PERIOD_S, stop"));
  }
  return b;
}

}  // namespace ussr
