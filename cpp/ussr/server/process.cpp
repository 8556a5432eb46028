// SPDX-License-Identifier: MIT
#include "process.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <thread>

#include "endpoint.h"
#include "ussr/error.h"

extern char** environ;

namespace ussr {

pid_t spawn_process(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  USSR_THROW_UNLESS(!argv.empty(), "a controller command needs an executable");
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) {
    std::string kv = *e;
    bool replaced = false;
    for (const std::string& x : env) replaced |= kv.compare(0, x.find('=') + 1, x, 0, x.find('=') + 1) == 0;
    if (!replaced) envs.push_back(kv);
  }
  envs.insert(envs.end(), env.begin(), env.end());
  std::vector<char*> av, ev;
  for (const std::string& a : argv) av.push_back(const_cast<char*>(a.c_str()));
  av.push_back(nullptr);
  for (const std::string& e : envs) ev.push_back(const_cast<char*>(e.c_str()));
  ev.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);
  // the child starts with default signal handling, whatever the simulator's Python installed
  sigset_t all;
  sigfillset(&all);
  posix_spawnattr_setsigdefault(&attr, &all);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  int rc = posix_spawn(&pid, av[0], &fa, &attr, av.data(), ev.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw ControllerError(cat("cannot start controller '", argv[0], "': ", std::strerror(rc)));
  return pid;
}

std::string reap_process(pid_t pid, double timeout) {
  const double deadline = wall_now() + timeout;
  for (;;) {
    int status = 0;
    pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      if (WIFEXITED(status)) return cat("exited with status ", WEXITSTATUS(status));
      if (WIFSIGNALED(status)) {
        int sig = WTERMSIG(status);
        return cat("was killed by signal ", sig, " (", strsignal(sig), ")");
      }
      return "ended";
    }
    if (r < 0) return "ended";  // already reaped
    if (wall_now() >= deadline) return "";
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void kill_process(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGKILL);
  reap_process(pid, 5.0);
}

}  // namespace ussr
