// SPDX-License-Identifier: MIT
// Internal: controller child processes (spawn in their own process group, reap, kill, describe).
#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

namespace ussr {

/// Start argv with extra "NAME=value" environment entries, stdout sent to stderr, in a new
/// process group (so a terminal's Ctrl-C reaches only the simulator); throws ControllerError.
pid_t spawn_process(const std::vector<std::string>& argv, const std::vector<std::string>& env);

/// Wait up to timeout [s] for pid to end; returns how it ended ("" if it is still running).
std::string reap_process(pid_t pid, double timeout);

/// Kill pid (SIGKILL) and reap it.
void kill_process(pid_t pid);

}  // namespace ussr
