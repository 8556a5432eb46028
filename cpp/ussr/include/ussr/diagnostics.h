// SPDX-License-Identifier: MIT
// Diagnostics: benchmarks against bare ODE and a check of the ODE error path.
#pragma once
#include "ussr/world.h"

namespace ussr {

/// Step the world's own ODE bodies, geoms and joints with a minimal ODE loop (plain near
/// callback, no ussr logic) and return wall microseconds per step. Time does not advance.
double bare_ode_us_per_step(World& w, int steps);

/// Call ODE with a bad argument; ODE's error handler must turn it into a PhysicsError.
void ode_error_self_test();

}  // namespace ussr
