/* SPDX-License-Identifier: MIT */
/* The fake simulator of the SDK tests (see fake_sim.h). */
#define _POSIX_C_SOURCE 200809L

#include "fake_sim.h"

#include <arpa/inet.h>
#include <errno.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

int fake_failures = 0;

static int counter = 0;

void fake_listen(FakeSim* s, int tcp) {
  memset(s, 0, sizeof *s);
  s->fd = -1, s->child = -1;
  if (tcp) {
    struct sockaddr_in a;
    socklen_t n = sizeof a;
    int one = 1;
    s->listen_fd = socket(AF_INET, SOCK_STREAM, 0);
    setsockopt(s->listen_fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    if (bind(s->listen_fd, (struct sockaddr*)&a, sizeof a) < 0) perror("bind"), exit(99);
    getsockname(s->listen_fd, (struct sockaddr*)&a, &n);
    snprintf(s->spec, sizeof s->spec, "tcp:127.0.0.1:%u", (unsigned)ntohs(a.sin_port));
  } else {
    struct sockaddr_un a;
    snprintf(s->path, sizeof s->path, "/tmp/ussr-sdk-test-%d-%d.sock", (int)getpid(), counter++);
    unlink(s->path);
    s->listen_fd = socket(AF_UNIX, SOCK_STREAM, 0);
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    strcpy(a.sun_path, s->path);
    if (bind(s->listen_fd, (struct sockaddr*)&a, sizeof a) < 0) perror("bind"), exit(99);
    snprintf(s->spec, sizeof s->spec, "unix:%s", s->path);
  }
  if (listen(s->listen_fd, 4) < 0) perror("listen"), exit(99);
}

/* the controller's environment */
static void child_env(FakeSim* s, int module) {
  char id[16];
  close(s->listen_fd);
  setenv("USSR_SOCKET", s->spec, 1);
  unsetenv("USSR_TOKEN");
  if (module >= 0) {
    snprintf(id, sizeof id, "%d", module);
    setenv("USSR_MODULE", id, 1);
  } else {
    unsetenv("USSR_MODULE");
  }
}

void fake_fork(FakeSim* s, int module, void (*fn)(void)) {
  fflush(NULL);
  s->child = fork();
  if (s->child == 0) {
    child_env(s, module);
    fn();
    exit(0);
  }
}

void fake_exec(FakeSim* s, int module, const char* path) {
  fflush(NULL);
  s->child = fork();
  if (s->child == 0) {
    child_env(s, module);
    execl(path, path, (char*)NULL);
    perror(path);
    _exit(127);
  }
}

/* wait until fd is readable; 1 if so, 0 on timeout */
static int readable(int fd, int timeout_ms) {
  struct pollfd p;
  int rc;
  p.fd = fd, p.events = POLLIN, p.revents = 0;
  while ((rc = poll(&p, 1, timeout_ms)) < 0 && errno == EINTR) continue;
  return rc > 0;
}

int fake_accept(FakeSim* s) {
  if (!readable(s->listen_fd, 5000)) {
    fprintf(stderr, "fake_sim: no controller connected\n");
    return -1;
  }
  s->fd = accept(s->listen_fd, NULL, NULL);
  return s->fd < 0 ? -1 : 0;
}

int fake_recv_raw(FakeSim* s, uint8_t* data, int n, int timeout_ms) {
  int got = 0;
  while (got < n) {
    ssize_t k;
    if (!readable(s->fd, timeout_ms)) break;
    k = recv(s->fd, data + got, (size_t)(n - got), 0);
    if (k <= 0) break;
    got += (int)k;
  }
  return got;
}

int fake_recv(FakeSim* s, FakeFrame* f, int timeout_ms) {
  uint8_t head[2], body[USSR_MAX_FRAME];
  uint16_t length = 0;
  if (fake_recv_raw(s, head, 2, timeout_ms) != 2) return -1;
  if (ussr_frame_peek(head, 2, &length) == USSR_E_FRAME) {
    fprintf(stderr, "fake_sim: bad frame length %u from the controller\n",
            (unsigned)(head[0] | head[1] << 8));
    return -1;
  }
  if (fake_recv_raw(s, body, length, timeout_ms) != length) return -1;
  f->op = body[0];
  f->size = (uint16_t)(length - 1);
  memcpy(f->data, body + 1, f->size);
  return 0;
}

void fake_send_raw(FakeSim* s, const uint8_t* data, uint16_t n) {
  if (send(s->fd, data, n, MSG_NOSIGNAL) != (ssize_t)n) fprintf(stderr, "fake_sim: send failed\n");
}

/* build one frame with cursors and send it */
static uint8_t frame[USSR_MAX_FRAME + 2];
static UssrCursor out;
static uint16_t out_start;

static UssrCursor* begin(UssrOpcode op) {
  out = ussr_cursor(frame, sizeof frame);
  out_start = ussr_frame_begin(&out, op);
  return &out;
}

static void end(FakeSim* s) {
  if (ussr_frame_end(&out, out_start) != USSR_OK) fprintf(stderr, "fake_sim: frame too big\n"), exit(99);
  fake_send_raw(s, frame, out.pos);
}

void fake_welcome(FakeSim* s, uint16_t version, uint16_t module, uint16_t count, uint32_t seed, uint32_t time,
                  uint8_t family, uint8_t connectors, const char* name, const char* args) {
  fake_welcome_joints(s, version, module, count, seed, time, family, connectors, 1, name, args);
}

void fake_welcome_joints(FakeSim* s, uint16_t version, uint16_t module, uint16_t count, uint32_t seed, uint32_t time,
                         uint8_t family, uint8_t connectors, uint8_t joints, const char* name, const char* args) {
  UssrCursor* c = begin(USSR_OP_WELCOME);
  ussr_put_u16(c, version);
  ussr_put_u16(c, module);
  ussr_put_u16(c, count);
  ussr_put_u32(c, seed);
  ussr_put_u32(c, time);
  ussr_put_u8(c, family);
  ussr_put_u8(c, connectors);
  ussr_put_u8(c, joints);
  ussr_put_u8(c, (uint8_t)strlen(name));
  ussr_put_bytes(c, (const uint8_t*)name, (uint16_t)strlen(name));
  ussr_put_u8(c, (uint8_t)strlen(args));
  ussr_put_bytes(c, (const uint8_t*)args, (uint16_t)strlen(args));
  end(s);
}

void fake_tick(FakeSim* s, uint32_t time, uint8_t packets, const FakeAtron* a) {
  FakeAtron zero;
  UssrCursor* c = begin(USSR_OP_TICK);
  int i;
  if (!a) memset(&zero, 0, sizeof zero), a = &zero;
  ussr_put_u32(c, time);
  ussr_put_u8(c, packets);
  ussr_put_u8(c, (uint8_t)(USSR_ATRON_SENSOR_BYTES + (a->with_proximity ? 8 : 0)));
  ussr_put_f32(c, a->angle);
  ussr_put_f32(c, a->speed);
  ussr_put_u8(c, a->flags);
  ussr_put_u8(c, a->connected);
  ussr_put_u8(c, a->latch);
  ussr_put_u8(c, a->nearby);
  for (i = 0; i < 3; ++i) ussr_put_i8(c, a->tilt[i]);
  if (a->with_proximity) ussr_put_bytes(c, a->proximity, 8);
  end(s);
}

void fake_tick_mtran(FakeSim* s, uint32_t time, uint8_t packets, const FakeMtran* a) {
  FakeMtran zero;
  UssrCursor* c = begin(USSR_OP_TICK);
  int i;
  if (!a) memset(&zero, 0, sizeof zero), a = &zero;
  ussr_put_u32(c, time);
  ussr_put_u8(c, packets);
  ussr_put_u8(c, (uint8_t)(USSR_MTRAN_SENSOR_BYTES + (a->with_proximity ? 6 : 0)));
  for (i = 0; i < 2; ++i) ussr_put_f32(c, a->angle[i]);
  for (i = 0; i < 2; ++i) ussr_put_f32(c, a->speed[i]);
  ussr_put_u8(c, a->flags);
  ussr_put_u8(c, a->connected);
  ussr_put_u8(c, a->latch);
  ussr_put_u8(c, a->nearby);
  for (i = 0; i < 3; ++i) ussr_put_i8(c, a->tilt[i]);
  if (a->with_proximity) ussr_put_bytes(c, a->proximity, 6);
  end(s);
}

void fake_packet(FakeSim* s, uint8_t channel, const void* data, uint8_t size) {
  UssrCursor* c = begin(USSR_OP_PACKET);
  ussr_put_u8(c, channel);
  ussr_put_u8(c, size);
  ussr_put_bytes(c, (const uint8_t*)data, size);
  end(s);
}

void fake_op(FakeSim* s, uint8_t op) {
  begin((UssrOpcode)op);
  end(s);
}

/* print a frame for a failure report */
static void dump(const char* label, uint8_t op, const uint8_t* p, uint16_t n) {
  uint16_t i;
  fprintf(stderr, "  %s: op 0x%02x, %u bytes:", label, op, (unsigned)n);
  for (i = 0; i < n; ++i) fprintf(stderr, " %02x", p[i]);
  fprintf(stderr, "\n");
}

int fake_expect(FakeSim* s, uint8_t op, const uint8_t* payload, uint16_t size, const char* what) {
  FakeFrame f;
  if (fake_recv(s, &f, 3000) != 0) {
    fprintf(stderr, "fake_sim: expected %s, got nothing\n", what);
    ++fake_failures;
    return -1;
  }
  if (f.op != op || f.size != size || memcmp(f.data, payload, size) != 0) {
    fprintf(stderr, "fake_sim: expected %s\n", what);
    dump("expected", op, payload, size);
    dump("received", f.op, f.data, f.size);
    ++fake_failures;
    return -1;
  }
  return 0;
}

int fake_expect_hello(FakeSim* s, uint16_t module) {
  uint8_t p[5];
  UssrCursor c = ussr_cursor(p, sizeof p);
  ussr_put_u16(&c, USSR_PROTOCOL_VERSION);
  ussr_put_u16(&c, module);
  ussr_put_u8(&c, 0); /* no USSR_TOKEN in the tests' environment */
  return fake_expect(s, USSR_OP_HELLO, p, 5, "HELLO");
}

int fake_expect_sleep(FakeSim* s, uint32_t wake, uint8_t flags) {
  uint8_t p[5];
  char what[64];
  UssrCursor c = ussr_cursor(p, sizeof p);
  ussr_put_u32(&c, wake);
  ussr_put_u8(&c, flags);
  snprintf(what, sizeof what, "SLEEP(%lu, %u)", (unsigned long)wake, (unsigned)flags);
  return fake_expect(s, USSR_OP_SLEEP, p, 5, what);
}

int fake_expect_log(FakeSim* s, const char* text) {
  uint8_t p[USSR_MAX_FRAME];
  char what[200];
  UssrCursor c = ussr_cursor(p, sizeof p);
  ussr_put_u8(&c, (uint8_t)strlen(text));
  ussr_put_bytes(&c, (const uint8_t*)text, (uint16_t)strlen(text));
  snprintf(what, sizeof what, "LOG \"%s\"", text);
  return fake_expect(s, USSR_OP_LOG, p, c.pos, what);
}

int fake_expect_rotate_to(FakeSim* s, float angle, int8_t dir) {
  FakeFrame f;
  UssrCursor c;
  float got;
  if (fake_recv(s, &f, 3000) != 0 || f.op != USSR_OP_ROTATE_TO || f.size != 6) {
    fprintf(stderr, "fake_sim: expected ROTATE_TO(%g, %d)\n", (double)angle, dir);
    ++fake_failures;
    return -1;
  }
  c = ussr_cursor(f.data, f.size);
  if (ussr_get_u8(&c) != 0) ++fake_failures, fprintf(stderr, "fake_sim: ROTATE_TO joint is not 0\n");
  got = ussr_get_f32(&c);
  if (fabsf(got - angle) > 1e-5f || ussr_get_i8(&c) != dir) {
    fprintf(stderr, "fake_sim: expected ROTATE_TO(%g, %d), got angle %g dir %d\n", (double)angle, dir,
            (double)got, (int8_t)f.data[5]);
    ++fake_failures;
    return -1;
  }
  return 0;
}

int fake_expect_rotate_joint(FakeSim* s, uint8_t joint, float angle, int8_t dir) {
  FakeFrame f;
  UssrCursor c;
  uint8_t j;
  float got;
  int8_t d;
  if (fake_recv(s, &f, 3000) != 0 || f.op != USSR_OP_ROTATE_TO || f.size != 6) {
    fprintf(stderr, "fake_sim: expected ROTATE_TO(%u, %g, %d)\n", (unsigned)joint, (double)angle, dir);
    ++fake_failures;
    return -1;
  }
  c = ussr_cursor(f.data, f.size);
  j = ussr_get_u8(&c);
  got = ussr_get_f32(&c);
  d = ussr_get_i8(&c);
  if (j != joint || fabsf(got - angle) > 1e-5f || d != dir) {
    fprintf(stderr, "fake_sim: expected ROTATE_TO(%u, %g, %d), got (%u, %g, %d)\n", (unsigned)joint, (double)angle,
            dir, (unsigned)j, (double)got, d);
    ++fake_failures;
    return -1;
  }
  return 0;
}

void fake_hangup(FakeSim* s) {
  if (s->fd >= 0) close(s->fd);
  s->fd = -1;
}

int fake_wait(FakeSim* s, int timeout_ms) {
  int status, waited = 0;
  struct timespec ts = {0, 10 * 1000 * 1000};
  if (s->child < 0) return -1;
  for (;;) {
    pid_t r = waitpid(s->child, &status, WNOHANG);
    if (r == s->child) break;
    if (waited >= timeout_ms) {
      kill(s->child, SIGKILL);
      waitpid(s->child, &status, 0);
      s->child = -1;
      return -1;
    }
    nanosleep(&ts, NULL);
    waited += 10;
  }
  s->child = -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

void fake_close(FakeSim* s) {
  fake_hangup(s);
  if (s->child > 0) fake_wait(s, 1000);
  if (s->listen_fd >= 0) close(s->listen_fd);
  s->listen_fd = -1;
  if (s->path[0]) unlink(s->path);
}
