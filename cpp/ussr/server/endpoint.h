// SPDX-License-Identifier: MIT
// Internal: the listening socket of the controller host (Unix domain or TCP) and non-blocking I/O.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace ussr {

/// A listening socket; removes its Unix socket file when closed.
class Listener {
 public:
  /// Bind and listen on "unix:/path", a bare path, or "tcp:HOST:PORT"; throws ControllerError on failure.
  explicit Listener(const std::string& endpoint);
  ~Listener();
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  /// The endpoint with the TCP port resolved.
  const std::string& endpoint() const { return endpoint_; }
  int fd() const { return fd_; }
  /// Accept one pending connection (non-blocking, close-on-exec), or -1 if none.
  int accept_one();
  void close();

 private:
  int fd_ = -1;
  std::string endpoint_, unix_path_;
};

/// Write all bytes to a non-blocking socket, waiting at most timeout [s]; empty string on success,
/// else the reason.
std::string write_all(int fd, const std::uint8_t* data, size_t n, double timeout);

/// Read what is available into buf; returns bytes read, 0 on end of stream, -1 if nothing yet,
/// -2 on error.
long read_some(int fd, std::vector<std::uint8_t>& buf);

/// Monotonic wall clock [s].
double wall_now();

}  // namespace ussr
