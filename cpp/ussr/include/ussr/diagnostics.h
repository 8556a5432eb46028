// SPDX-License-Identifier: MIT
// Diagnostics: benchmarks against bare ODE and a check of the ODE error path.
#pragma once
#include "ussr/world.h"

namespace ussr {

/// Step the world's own ODE bodies, geoms and joints with a minimal ODE loop (no ussr logic) and
/// return wall microseconds per step; time does not advance. With same_contacts the near callback
/// skips the pairs ussr skips (same module, latched neighbours), else only joint-connected bodies.
double bare_ode_us_per_step(World& w, int steps, bool same_contacts = true);

/// Call ODE with a bad argument; ODE's error handler must turn it into a PhysicsError.
void ode_error_self_test();

}  // namespace ussr
