// SPDX-License-Identifier: MIT
#include "process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/random.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "endpoint.h"
#include "ussr/error.h"

extern char** environ;

namespace ussr {

namespace {
// in the child between fork and exec: async-signal-safe calls only
[[noreturn]] void exec_child(char* const* av, char* const* ev, pid_t parent, int report) {
  // die with the simulator (also with SIGKILL of it); the check covers a parent gone already
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(127);
  setpgid(0, 0);
  int null = open("/dev/null", O_RDONLY);
  if (null >= 0) dup2(null, STDIN_FILENO), close(null);
  dup2(STDERR_FILENO, STDOUT_FILENO);
  // default signal handling and no blocked signals, whatever the simulator's Python installed
  struct sigaction dfl{};
  dfl.sa_handler = SIG_DFL;
  for (int s = 1; s < NSIG; ++s) sigaction(s, &dfl, nullptr);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  execve(av[0], av, ev);
  int err = errno;  // exec failed: tell the parent why through the close-on-exec pipe
  (void)!write(report, &err, sizeof err);
  _exit(127);
}
}  // namespace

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

  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0)
    throw ControllerError(cat("cannot start controller '", argv[0], "': ", std::strerror(errno)));
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) exec_child(av.data(), ev.data(), parent, report[1]);
  const int fork_errno = errno;
  close(report[1]);
  if (pid < 0) {
    close(report[0]);
    throw ControllerError(cat("cannot start controller '", argv[0], "': ", std::strerror(fork_errno)));
  }
  setpgid(pid, pid);  // also here, so the group exists before the parent may kill it
  int err = 0;
  ssize_t n;
  do n = read(report[0], &err, sizeof err);
  while (n < 0 && errno == EINTR);
  close(report[0]);
  if (n == static_cast<ssize_t>(sizeof err)) {
    waitpid(pid, nullptr, 0);
    throw ControllerError(cat("cannot start controller '", argv[0], "': ", std::strerror(err)));
  }
  return pid;
}

std::string reap_process(pid_t pid, double timeout) {
  const double deadline = wall_now() + timeout;
  for (;;) {
    // look without reaping, so the group id cannot be reused before its rest is killed
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0)
      return "ended";  // reaped before
    if (info.si_pid == pid) {
      kill(-pid, SIGKILL);  // the children it left behind
      int status = 0;
      waitpid(pid, &status, 0);
      if (WIFEXITED(status)) return cat("exited with status ", WEXITSTATUS(status));
      if (WIFSIGNALED(status)) {
        int sig = WTERMSIG(status);
        return cat("was killed by signal ", sig, " (", strsignal(sig), ")");
      }
      return "ended";
    }
    if (wall_now() >= deadline) return "";
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void kill_process(pid_t pid) {
  if (pid <= 0) return;
  kill(-pid, SIGKILL);
  kill(pid, SIGKILL);  // in case it left its group
  reap_process(pid, 5.0);
}

double process_cpu_time(pid_t pid) {
  clockid_t clock;
  timespec ts{};
  if (clock_getcpuclockid(pid, &clock) != 0 || clock_gettime(clock, &ts) != 0) return -1;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string random_token(int bytes) {
  static const char* hex = "0123456789abcdef";
  std::vector<unsigned char> raw(static_cast<size_t>(bytes));
  size_t got = 0;
  while (got < raw.size()) {
    ssize_t n = getrandom(raw.data() + got, raw.size() - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw ControllerError(cat("cannot make a controller token: ", std::strerror(errno)));
    got += static_cast<size_t>(n);
  }
  std::string out;
  for (unsigned char c : raw) out += hex[c >> 4], out += hex[c & 15];
  return out;
}

}  // namespace ussr
