// SPDX-License-Identifier: MIT
#include "endpoint.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "ussr/error.h"

namespace ussr {

namespace {
[[noreturn]] void fail(const std::string& endpoint, const std::string& what) {
  throw ControllerError(cat("controller endpoint '", endpoint, "': ", what));
}

void set_nonblocking(int fd) {
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  fcntl(fd, F_SETFD, FD_CLOEXEC);
}
}  // namespace

Listener::Listener(const std::string& endpoint) : endpoint_(endpoint) {
  if (endpoint.rfind("tcp:", 0) == 0) {
    // tcp:HOST:PORT
    std::string rest = endpoint.substr(4);
    size_t colon = rest.rfind(':');
    if (colon == std::string::npos) fail(endpoint, "expected tcp:HOST:PORT");
    std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
    addrinfo hints{}, *res = nullptr;
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    // no host: the loopback interface only; another machine must be asked for by address
    if (host.empty()) host = "127.0.0.1";
    if (int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &res); rc != 0) fail(endpoint, gai_strerror(rc));
    fd_ = socket(res->ai_family, res->ai_socktype, 0);
    int one = 1;
    setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    int rc = fd_ < 0 ? -1 : bind(fd_, res->ai_addr, res->ai_addrlen);
    freeaddrinfo(res);
    if (rc != 0) {
      std::string why = std::strerror(errno);
      close();
      fail(endpoint, why);
    }
    sockaddr_in bound{};
    socklen_t len = sizeof bound;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
    endpoint_ = cat("tcp:", host, ":", ntohs(bound.sin_port));
  } else {
    std::string path = endpoint.rfind("unix:", 0) == 0 ? endpoint.substr(5) : endpoint;
    sockaddr_un addr{};
    if (path.empty() || path.size() >= sizeof addr.sun_path)
      fail(endpoint, cat("a Unix socket path must have 1 to ", sizeof addr.sun_path - 1, " characters"));
    // a socket file left by a run that died is stale: nobody listens on it, so it can go
    struct stat st{};
    if (lstat(path.c_str(), &st) == 0) {
      if (!S_ISSOCK(st.st_mode)) fail(endpoint, "the path exists and is not a socket");
      int probe = socket(AF_UNIX, SOCK_STREAM, 0);
      addr.sun_family = AF_UNIX;
      std::memcpy(addr.sun_path, path.c_str(), path.size());
      bool live = ::connect(probe, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
      ::close(probe);
      if (live) fail(endpoint, "another simulator is listening there");
      unlink(path.c_str());
    }
    fd_ = socket(AF_UNIX, SOCK_STREAM, 0);
    addr.sun_family = AF_UNIX;
    std::memcpy(addr.sun_path, path.c_str(), path.size());
    if (fd_ < 0 || bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      std::string why = std::strerror(errno);
      close();
      fail(endpoint, why);
    }
    unix_path_ = path;
    endpoint_ = "unix:" + path;
  }
  if (listen(fd_, 64) != 0) {
    std::string why = std::strerror(errno);
    close();
    fail(endpoint, why);
  }
  set_nonblocking(fd_);
}

Listener::~Listener() { close(); }

void Listener::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!unix_path_.empty()) unlink(unix_path_.c_str());
  unix_path_.clear();
}

int Listener::accept_one() {
  if (fd_ < 0) return -1;
  int fd = ::accept(fd_, nullptr, nullptr);
  if (fd < 0) return -1;
  set_nonblocking(fd);
  int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // fails harmlessly on Unix sockets
  return fd;
}

std::string write_all(int fd, const std::uint8_t* data, size_t n, double timeout) {
  const double deadline = wall_now() + timeout;
  while (n > 0) {
    ssize_t k = send(fd, data, n, MSG_NOSIGNAL);
    if (k > 0) {
      data += k, n -= static_cast<size_t>(k);
      continue;
    }
    if (k < 0 && errno == EINTR) continue;
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      double left = deadline - wall_now();
      if (left <= 0) return "its socket stayed full (it stopped reading)";
      pollfd p{fd, POLLOUT, 0};
      poll(&p, 1, static_cast<int>(left * 1000) + 1);
      continue;
    }
    return k < 0 ? std::string(std::strerror(errno)) : std::string("write failed");
  }
  return "";
}

long read_some(int fd, std::vector<std::uint8_t>& buf) {
  std::uint8_t tmp[4096];
  for (;;) {
    ssize_t k = recv(fd, tmp, sizeof tmp, 0);
    if (k > 0) {
      buf.insert(buf.end(), tmp, tmp + k);
      return k;
    }
    if (k == 0) return 0;
    if (errno == EINTR) continue;
    return (errno == EAGAIN || errno == EWOULDBLOCK) ? -1 : -2;
  }
}

double wall_now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace ussr
