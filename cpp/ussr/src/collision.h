// SPDX-License-Identifier: MIT
// Internal: the near callback that turns colliding geom pairs into ODE contact joints.
#pragma once
#include <ode/ode.h>

#include "ussr/world.h"

namespace ussr {

// A geom's user data says what it is: part p is p + 1, the ground plane 0 (nullptr), terrain piece k is -(k + 1).

/// User data of terrain piece k's geom.
inline void* terrain_geom_data(int k) { return reinterpret_cast<void*>(-static_cast<intptr_t>(k) - 1); }

/// The terrain piece of a geom's user data, or -1.
inline int terrain_of(void* data) {
  const intptr_t v = reinterpret_cast<intptr_t>(data);
  return v < 0 ? static_cast<int>(-v - 1) : -1;
}

/// dSpaceCollide's data for near_callback.
struct NearData {
  World::Impl* impl;
  bool joint_filter_only;  // bench_bare: skip only bodies a joint connects, not same-module and latched pairs
};

/// Contact joints for one geom pair into impl->contacts, counted in stats.contacts and recorded in
/// contact_edges for the islands.
void near_callback(void* data, dGeomID g1, dGeomID g2);

}  // namespace ussr
