/* SPDX-License-Identifier: MIT */
/* The host transport: a POSIX stream socket to the simulator, named by the environment.
 *   USSR_SOCKET  unix:/path, /path (a bare path), or tcp:HOST:PORT (HOST may be [v6addr])
 *   USSR_MODULE  the module index to ask for (absent or empty: any free module)
 *   USSR_TOKEN   the secret that proves the module is ours (given by the simulator)
 * Outbound bytes are buffered for the whole turn and sent at flush; inbound bytes are read in
 * blocks. Setup errors exit with status 2, the end of the link with status 0. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/un.h>
#include <unistd.h>

#include "protocol.h"
#include "transport.h"

#ifndef MSG_NOSIGNAL
#define MSG_NOSIGNAL 0 /* then SO_NOSIGPIPE (below) keeps a closed peer from killing us */
#endif

static int fd = -1;
static int exiting = 0;
static uint8_t wbuf[4096];
static size_t wlen = 0;
static uint8_t rbuf[4096];
static size_t rpos = 0, rlen = 0;

/* ---- errors ------------------------------------------------------------------------------- */

/* a setup error: say what and exit with USSR_EXIT_SETUP */
USSR_NORETURN static void setup_error(const char* what, const char* detail) {
  fprintf(stderr, "ussr: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
  exit(USSR_EXIT_SETUP);
}

/* the link is gone: a short note (with errno unless the peer just closed), then a normal end */
USSR_NORETURN static void link_lost(const char* how, int err) {
  static char note[160];
  snprintf(note, sizeof note, "%s%s%s", how, err ? ": " : "", err ? strerror(err) : "");
  wlen = 0;
  ussr_transport_exit(USSR_EXIT_OK, note);
}

/* ---- connecting --------------------------------------------------------------------------- */

/* finish a connect() that a signal interrupted: wait until it completes, then take its result */
static int connect_retry(int s) {
  struct pollfd p;
  int err = 0, rc;
  socklen_t len = sizeof err;
  p.fd = s, p.events = POLLOUT, p.revents = 0;
  while ((rc = poll(&p, 1, -1)) < 0 && errno == EINTR) continue;
  if (rc < 0 || getsockopt(s, SOL_SOCKET, SO_ERROR, &err, &len) < 0) return -1;
  if (err) errno = err;
  return err ? -1 : 0;
}

static int connect_eintr(int s, const struct sockaddr* a, socklen_t n) {
  if (connect(s, a, n) == 0) return 0;
  return errno == EINTR ? connect_retry(s) : -1;
}

static void no_sigpipe(int s) {
#ifdef SO_NOSIGPIPE
  int one = 1;
  setsockopt(s, SOL_SOCKET, SO_NOSIGPIPE, &one, sizeof one);
#else
  (void)s;
#endif
}

static int open_unix(const char* spec, const char* path) {
  struct sockaddr_un a;
  int s;
  if (!*path) setup_error("USSR_SOCKET has an empty socket path", spec);
  if (strlen(path) >= sizeof a.sun_path) setup_error("USSR_SOCKET path is too long for a Unix socket", path);
  memset(&a, 0, sizeof a);
  a.sun_family = AF_UNIX;
  memcpy(a.sun_path, path, strlen(path) + 1);
  s = socket(AF_UNIX, SOCK_STREAM, 0);
  if (s < 0) setup_error("cannot create a Unix socket", strerror(errno));
  if (connect_eintr(s, (const struct sockaddr*)&a, (socklen_t)sizeof a) < 0) {
    fprintf(stderr, "ussr: cannot connect to the simulator at USSR_SOCKET=%s: %s\n", spec, strerror(errno));
    exit(USSR_EXIT_SETUP);
  }
  return s;
}

static int open_tcp(const char* spec, const char* hostport) {
  char host[256];
  const char* colon = strrchr(hostport, ':');
  const char* port;
  struct addrinfo hints, *list, *ai;
  size_t n;
  int s = -1, rc, err = 0, one = 1;
  /* HOST:PORT, with [brackets] allowed around an IPv6 host */
  if (!colon || !colon[1]) setup_error("USSR_SOCKET must be tcp:HOST:PORT", spec);
  port = colon + 1;
  n = (size_t)(colon - hostport);
  if (n >= 2 && hostport[0] == '[' && hostport[n - 1] == ']') ++hostport, n -= 2;
  if (!n || n >= sizeof host) setup_error("USSR_SOCKET has no usable host in tcp:HOST:PORT", spec);
  memcpy(host, hostport, n);
  host[n] = 0;
  for (n = 0; port[n]; ++n)
    if (port[n] < '0' || port[n] > '9') setup_error("USSR_SOCKET has a port that is not a number", spec);
  memset(&hints, 0, sizeof hints);
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  rc = getaddrinfo(host, port, &hints, &list);
  if (rc != 0) {
    fprintf(stderr, "ussr: cannot resolve the host of USSR_SOCKET=%s: %s\n", spec, gai_strerror(rc));
    exit(USSR_EXIT_SETUP);
  }
  /* the first address that accepts */
  for (ai = list; ai; ai = ai->ai_next) {
    s = socket(ai->ai_family, ai->ai_socktype, ai->ai_protocol);
    if (s < 0) {
      err = errno;
      continue;
    }
    if (connect_eintr(s, ai->ai_addr, ai->ai_addrlen) == 0) break;
    err = errno;
    close(s);
    s = -1;
  }
  freeaddrinfo(list);
  if (s < 0) {
    fprintf(stderr, "ussr: cannot connect to the simulator at USSR_SOCKET=%s: %s\n", spec, strerror(err));
    exit(USSR_EXIT_SETUP);
  }
  /* a turn is one small burst each way: do not let Nagle hold it back */
  setsockopt(s, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return s;
}

/* USSR_MODULE: a decimal index, or any module if absent or empty */
static uint16_t module_from_env(void) {
  const char* v = getenv("USSR_MODULE");
  unsigned long id = 0;
  const char* p;
  if (!v || !*v) return USSR_ANY_MODULE;
  for (p = v; *p; ++p) {
    if (*p < '0' || *p > '9' || p - v >= 6) {
      id = USSR_ANY_MODULE;
      break;
    }
    id = id * 10 + (unsigned long)(*p - '0');
  }
  if (id >= USSR_ANY_MODULE) {
    fprintf(stderr, "ussr: USSR_MODULE='%s' is not a module index (0..%d)\n", v, USSR_ANY_MODULE - 1);
    exit(USSR_EXIT_SETUP);
  }
  return (uint16_t)id;
}

uint8_t ussr_transport_token(uint8_t* buf, uint8_t max) {
  const char* v = getenv("USSR_TOKEN");
  size_t n = v ? strlen(v) : 0;
  if (n > max) {
    fprintf(stderr, "ussr: USSR_TOKEN has %u bytes (at most %u)\n", (unsigned)n, (unsigned)max);
    exit(USSR_EXIT_SETUP);
  }
  memcpy(buf, v ? v : "", n);
  return (uint8_t)n;
}

uint16_t ussr_transport_open(void) {
  const char* spec = getenv("USSR_SOCKET");
  uint16_t module = module_from_env();
  if (fd >= 0) close(fd);
  fd = -1, wlen = 0, rpos = rlen = 0;
  if (!spec || !*spec) setup_error("USSR_SOCKET is not set (expected unix:/path, /path or tcp:HOST:PORT)", 0);
  if (!strncmp(spec, "tcp:", 4))
    fd = open_tcp(spec, spec + 4);
  else
    fd = open_unix(spec, strncmp(spec, "unix:", 5) ? spec : spec + 5);
  no_sigpipe(fd);
  return module;
}

/* ---- bytes -------------------------------------------------------------------------------- */

void ussr_transport_flush(void) {
  size_t off = 0;
  while (off < wlen) {
    ssize_t n = send(fd, wbuf + off, wlen - off, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (exiting) break; /* already on the way out: drop the rest */
      if (n == 0 || errno == EPIPE || errno == ECONNRESET) link_lost("the simulator closed the connection", 0);
      link_lost("writing to the simulator failed", errno);
    }
    off += (size_t)n;
  }
  wlen = 0;
}

void ussr_transport_write(const uint8_t* data, uint16_t n) {
  if (wlen + n > sizeof wbuf) ussr_transport_flush();
  memcpy(wbuf + wlen, data, n);
  wlen += n;
}

void ussr_transport_read(uint8_t* data, uint16_t n) {
  /* whatever we owe the simulator goes first, or both sides would wait */
  if (wlen) ussr_transport_flush();
  while (n) {
    size_t k;
    if (rpos == rlen) {
      ssize_t got = recv(fd, rbuf, sizeof rbuf, 0);
      if (got < 0 && errno == EINTR) continue;
      if (got == 0 || (got < 0 && errno == ECONNRESET)) link_lost("the simulator closed the connection", 0);
      if (got < 0) link_lost("reading from the simulator failed", errno);
      rpos = 0, rlen = (size_t)got;
    }
    k = rlen - rpos < n ? rlen - rpos : n;
    memcpy(data, rbuf + rpos, k);
    rpos += k, data += k, n = (uint16_t)(n - k);
  }
}

/* ---- notes and the end -------------------------------------------------------------------- */

void ussr_transport_note(const char* text) { fprintf(stderr, "ussr: %s\n", text); }

void ussr_transport_exit(uint8_t code, const char* reason) {
  if (!exiting) {
    exiting = 1;
    if (fd >= 0) ussr_transport_flush();
  }
  if (reason) fprintf(stderr, "ussr: %s\n", reason);
  if (fd >= 0) close(fd);
  fd = -1;
  exit(code);
}
