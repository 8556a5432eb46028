// SPDX-License-Identifier: MIT
// Internal: ODE's one process-global init behind a ref-counted guard, and throwing handlers.
#pragma once
#include <cstdint>

namespace ussr {

/// Holds ODE initialised while any instance lives; installs handlers that throw PhysicsError.
class OdeLibrary {
 public:
  OdeLibrary();
  ~OdeLibrary();
  OdeLibrary(const OdeLibrary&) = delete;
  OdeLibrary& operator=(const OdeLibrary&) = delete;
};

/// Marks one World as stepping in this process; throws PhysicsError if another one already is.
/// ODE warnings during the scope are counted in *messages.
class SteppingScope {
 public:
  explicit SteppingScope(std::int64_t* messages);
  ~SteppingScope();
  SteppingScope(const SteppingScope&) = delete;
  SteppingScope& operator=(const SteppingScope&) = delete;
};

}  // namespace ussr
