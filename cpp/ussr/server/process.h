// SPDX-License-Identifier: MIT
// Internal: controller child processes (spawn in their own process group, reap, kill, describe).
#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

namespace ussr {

/// Start argv with extra "NAME=value" environment entries, stdin from /dev/null, stdout sent to
/// stderr, in a new process group (a terminal's Ctrl-C reaches only the simulator; the group is
/// killed as one), and killed by the kernel if the simulator dies (PR_SET_PDEATHSIG). Throws
/// ControllerError.
pid_t spawn_process(const std::vector<std::string>& argv, const std::vector<std::string>& env);

/// Wait up to timeout [s] for pid to end; returns how it ended ("" if it is still running). Once
/// the process has ended, what is left of its process group (its children) is killed.
std::string reap_process(pid_t pid, double timeout);

/// Kill pid's process group (SIGKILL) and reap pid.
void kill_process(pid_t pid);

/// CPU time pid has used so far [s] (user + system, all threads); negative if it cannot be read.
double process_cpu_time(pid_t pid);

/// A random token of 2 * bytes lower-case hex digits (from the kernel's random source).
std::string random_token(int bytes);

}  // namespace ussr
