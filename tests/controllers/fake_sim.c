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
    fprintf(stderr, "fake_sim: bad frame length %u from the controller\n", (unsigned)(head[0] | head[1] << 8));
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

/* encode one frame with the protocol's codec and send it */
static uint8_t frame[USSR_MAX_FRAME + 2];

static UssrCursor* out(void) {
  static UssrCursor c;
  c = ussr_cursor(frame, sizeof frame);
  return &c;
}

static void sent(FakeSim* s, const UssrCursor* c, int8_t status) {
  if (status != USSR_OK) fprintf(stderr, "fake_sim: cannot encode: %s\n", ussr_status_text(status)), exit(99);
  fake_send_raw(s, frame, c->pos);
}

void fake_welcome(FakeSim* s, uint16_t version, uint16_t module, uint16_t count, uint32_t seed, uint32_t time,
                  uint8_t family, uint8_t connectors, const char* name, const char* args) {
  fake_welcome_joints(s, version, module, count, seed, time, family, connectors, 1, name, args);
}

void fake_welcome_joints(FakeSim* s, uint16_t version, uint16_t module, uint16_t count, uint32_t seed, uint32_t time,
                         uint8_t family, uint8_t connectors, uint8_t joints, const char* name, const char* args) {
  UssrWelcome m;
  UssrCursor* c = out();
  m.version = version, m.module = module, m.module_count = count, m.seed = seed, m.time = time;
  m.family = family, m.connectors = connectors, m.joints = joints;
  m.name_size = (uint8_t)strlen(name), m.name = (const uint8_t*)name;
  m.args_size = (uint8_t)strlen(args), m.args = (const uint8_t*)args;
  sent(s, c, ussr_encode_welcome(c, &m));
}

/* a TICK around a sensor block encoded into block */
static void tick(FakeSim* s, uint32_t time, uint8_t packets, const uint8_t* block, const UssrCursor* b) {
  UssrTick m;
  UssrCursor* c = out();
  if (b->status != USSR_OK) fprintf(stderr, "fake_sim: cannot encode the sensors\n"), exit(99);
  m.time = time, m.packets = packets, m.sensor_size = (uint8_t)b->pos, m.sensors = block;
  sent(s, c, ussr_encode_tick(c, &m));
}

/* the connector part from the test's fields */
static void connectors(UssrConnectorSensors* k, uint8_t connected, uint8_t latch, uint8_t nearby, const int8_t* tilt,
                       uint8_t count, const uint8_t* proximity) {
  memset(k, 0, sizeof *k);
  k->connected = connected, k->latch = latch, k->nearby = nearby;
  memcpy(k->tilt, tilt, 3);
  k->proximity_count = count;
  if (count) memcpy(k->proximity, proximity, count);
}

void fake_tick(FakeSim* s, uint32_t time, uint8_t packets, const FakeAtron* a) {
  FakeAtron zero;
  UssrAtronSensors m;
  uint8_t block[USSR_MAX_SENSOR_BYTES];
  UssrCursor b = ussr_cursor(block, sizeof block);
  if (!a) memset(&zero, 0, sizeof zero), a = &zero;
  m.angle = a->angle, m.speed = a->speed, m.flags = a->flags;
  connectors(&m.connectors, a->connected, a->latch, a->nearby, a->tilt, a->with_proximity ? 8 : 0, a->proximity);
  ussr_encode_atron_sensors(&b, &m);
  tick(s, time, packets, block, &b);
}

void fake_tick_mtran(FakeSim* s, uint32_t time, uint8_t packets, const FakeMtran* a) {
  FakeMtran zero;
  UssrMtranSensors m;
  uint8_t block[USSR_MAX_SENSOR_BYTES];
  UssrCursor b = ussr_cursor(block, sizeof block);
  int i;
  if (!a) memset(&zero, 0, sizeof zero), a = &zero;
  for (i = 0; i < 2; ++i) m.angle[i] = a->angle[i], m.speed[i] = a->speed[i];
  m.flags = a->flags;
  connectors(&m.connectors, a->connected, a->latch, a->nearby, a->tilt, a->with_proximity ? 6 : 0, a->proximity);
  ussr_encode_mtran_sensors(&b, &m);
  tick(s, time, packets, block, &b);
}

void fake_packet(FakeSim* s, uint8_t channel, const void* data, uint8_t size) {
  UssrPacket m;
  UssrCursor* c = out();
  m.channel = channel, m.size = size, m.data = (const uint8_t*)data;
  sent(s, c, ussr_encode_packet(c, &m));
}

void fake_bye(FakeSim* s) {
  UssrCursor* c = out();
  sent(s, c, ussr_encode_bye(c));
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

/* receive the next frame; 0 if it has opcode op and decodes (status from decode, which fills m) */
static int expect_frame(FakeSim* s, FakeFrame* f, uint8_t op, const char* what) {
  if (fake_recv(s, f, 3000) != 0) {
    fprintf(stderr, "fake_sim: expected %s, got nothing\n", what);
    ++fake_failures;
    return -1;
  }
  if (f->op != op) {
    fprintf(stderr, "fake_sim: expected %s\n", what);
    dump("received", f->op, f->data, f->size);
    ++fake_failures;
    return -1;
  }
  return 0;
}

/* a frame that came but does not decode or does not have the expected fields */
static int mismatch(const FakeFrame* f, int8_t status, const char* what) {
  fprintf(stderr, "fake_sim: expected %s (decoder: %s)\n", what, ussr_status_text(status));
  dump("received", f->op, f->data, f->size);
  ++fake_failures;
  return -1;
}

int fake_expect_hello(FakeSim* s, uint16_t module) {
  FakeFrame f;
  UssrHello m;
  int8_t st;
  if (expect_frame(s, &f, USSR_OP_HELLO, "HELLO") != 0) return -1;
  st = ussr_decode_hello(f.data, f.size, &m);
  /* no USSR_TOKEN in the tests' environment */
  return st == USSR_OK && m.module == module && m.token_size == 0 ? 0 : mismatch(&f, st, "HELLO");
}

int fake_expect_sleep(FakeSim* s, uint32_t wake, uint8_t flags) {
  FakeFrame f;
  UssrSleep m;
  char what[64];
  int8_t st;
  snprintf(what, sizeof what, "SLEEP(%lu, %u)", (unsigned long)wake, (unsigned)flags);
  if (expect_frame(s, &f, USSR_OP_SLEEP, what) != 0) return -1;
  st = ussr_decode_sleep(f.data, f.size, &m);
  return st == USSR_OK && m.wake == wake && m.flags == flags ? 0 : mismatch(&f, st, what);
}

int fake_expect_log(FakeSim* s, const char* text) {
  FakeFrame f;
  UssrString m;
  char what[200];
  int8_t st;
  snprintf(what, sizeof what, "LOG \"%s\"", text);
  if (expect_frame(s, &f, USSR_OP_LOG, what) != 0) return -1;
  st = ussr_decode_log(f.data, f.size, &m);
  return st == USSR_OK && m.size == strlen(text) && memcmp(m.text, text, m.size) == 0 ? 0 : mismatch(&f, st, what);
}

int fake_expect_rotate_to(FakeSim* s, float angle, int8_t dir) { return fake_expect_rotate_joint(s, 0, angle, dir); }

int fake_expect_rotate_joint(FakeSim* s, uint8_t joint, float angle, int8_t dir) {
  FakeFrame f;
  UssrRotateTo m;
  char what[80];
  int8_t st;
  snprintf(what, sizeof what, "ROTATE_TO(%u, %g, %d)", (unsigned)joint, (double)angle, dir);
  if (expect_frame(s, &f, USSR_OP_ROTATE_TO, what) != 0) return -1;
  st = ussr_decode_rotate_to(f.data, f.size, &m);
  if (st == USSR_OK && m.joint == joint && fabsf(m.angle - angle) <= 1e-5f && m.dir == dir) return 0;
  fprintf(stderr, "fake_sim: got ROTATE_TO(%u, %g, %d)\n", (unsigned)m.joint, (double)m.angle, m.dir);
  return mismatch(&f, st, what);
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
