/* SPDX-License-Identifier: MIT */
/* garbage (a fault-handling test, built for the tests only): after after_ms [ms] (default 0),
 * writes a malformed frame in place of its turn, then waits for the simulator to hang up.
 * Argument mode=
 *   oversize   a length field of 0xFFFF followed by a few bytes (the default)
 *   truncated  a SEND frame whose length promises more bytes than ever come
 *   badop      a well-formed frame with an opcode nobody knows
 *   random     64 random bytes
 * No SDK call writes a malformed frame, so this controller speaks the protocol itself: the
 * public codec (protocol.h) over a socket of its own (USSR_SOCKET, USSR_MODULE, USSR_TOKEN). */
#define _POSIX_C_SOURCE 200809L

#include <netdb.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "protocol.h"

static int fd = -1;

static void put(const uint8_t* p, size_t n) {
  while (n) {
    ssize_t k = write(fd, p, n);
    if (k <= 0) exit(0); /* the simulator has gone */
    p += k, n -= (size_t)k;
  }
}

static void get(uint8_t* p, size_t n) {
  while (n) {
    ssize_t k = read(fd, p, n);
    if (k <= 0) exit(0); /* the simulator closed the link: the run is over */
    p += k, n -= (size_t)k;
  }
}

/* the next frame: its opcode and payload in body (BYE ends the program, as it ends the SDK's) */
static uint8_t next(uint8_t* body, uint16_t* n) {
  uint8_t head[2];
  uint16_t length = 0;
  get(head, 2);
  if (ussr_frame_peek(head, 2, &length) != USSR_E_SHORT || length == 0) exit(3);
  get(body, length);
  *n = (uint16_t)(length - 1);
  if (body[0] == USSR_OP_BYE) exit(0);
  return body[0];
}

static void connect_to(const char* spec) {
  if (strncmp(spec, "tcp:", 4) == 0) {
    char host[128];
    const char* colon = strrchr(spec + 4, ':');
    struct addrinfo hints, *list;
    size_t n = colon ? (size_t)(colon - spec - 4) : 0;
    if (!colon || n == 0 || n >= sizeof host) exit(2);
    memcpy(host, spec + 4, n), host[n] = 0;
    memset(&hints, 0, sizeof hints);
    hints.ai_socktype = SOCK_STREAM;
    if (getaddrinfo(host, colon + 1, &hints, &list) != 0) exit(2);
    fd = socket(list->ai_family, SOCK_STREAM, 0);
    if (fd < 0 || connect(fd, list->ai_addr, list->ai_addrlen) != 0) exit(2);
    freeaddrinfo(list);
  } else {
    struct sockaddr_un a;
    const char* path = strncmp(spec, "unix:", 5) == 0 ? spec + 5 : spec;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    if (strlen(path) >= sizeof a.sun_path) exit(2);
    strcpy(a.sun_path, path);
    fd = socket(AF_UNIX, SOCK_STREAM, 0);
    if (fd < 0 || connect(fd, (struct sockaddr*)&a, sizeof a) != 0) exit(2);
  }
}

/* the value of key in "key=value key2=value2", or NULL */
static const char* arg(const char* args, const char* key) {
  size_t n = strlen(key);
  const char* p = args;
  for (; (p = strstr(p, key)) != NULL; p += n)
    if ((p == args || p[-1] == ' ') && p[n] == '=') return p + n + 1;
  return NULL;
}

static uint8_t is(const char* value, const char* word) {
  size_t n = strlen(word);
  return value && strncmp(value, word, n) == 0 && (value[n] == 0 || value[n] == ' ');
}

int main(void) {
  uint8_t frame[USSR_MAX_FRAME + 2], body[USSR_MAX_FRAME], bytes[64];
  char args[USSR_MAX_ARGS + 1];
  const char *spec = getenv("USSR_SOCKET"), *token = getenv("USSR_TOKEN"), *module = getenv("USSR_MODULE"), *mode;
  UssrCursor c = ussr_cursor(frame, sizeof frame);
  UssrHello hello;
  UssrWelcome w;
  UssrTick t;
  UssrSleep sleep;
  uint32_t until, rng;
  uint16_t n;
  uint8_t k, count = 0;
  if (!spec) return 2;
  connect_to(spec);
  /* HELLO, WELCOME and the first tick, through the codec */
  hello.version = USSR_PROTOCOL_VERSION;
  hello.module = module && *module ? (uint16_t)atoi(module) : USSR_ANY_MODULE;
  hello.token_size = token ? (uint8_t)strlen(token) : 0;
  hello.token = (const uint8_t*)token;
  if (ussr_encode_hello(&c, &hello) != USSR_OK) return 2;
  put(frame, c.pos);
  if (next(body, &n) != USSR_OP_WELCOME || ussr_decode_welcome(body + 1, n, &w) != USSR_OK) return 2;
  memcpy(args, w.args, w.args_size), args[w.args_size] = 0;
  rng = w.seed | 1u;
  if (next(body, &n) != USSR_OP_TICK || ussr_decode_tick(body + 1, n, &t) != USSR_OK) return 3;
  /* sleep until after_ms, skipping what comes meanwhile */
  until = t.time + (uint32_t)(arg(args, "after_ms") ? atol(arg(args, "after_ms")) : 0);
  while (t.time < until || count == 0) {
    for (k = t.packets; k; --k) next(body, &n);
    c = ussr_cursor(frame, sizeof frame);
    sleep.wake = until, sleep.flags = 0;
    ussr_encode_sleep(&c, &sleep);
    put(frame, c.pos);
    if (next(body, &n) != USSR_OP_TICK || ussr_decode_tick(body + 1, n, &t) != USSR_OK) return 3;
    count = 1;
  }
  /* the garbage, as raw bytes: what no encoder would write */
  mode = arg(args, "mode");
  n = 0;
  if (is(mode, "truncated")) {
    /* 40 bytes promised: opcode, channel 0, size 37, then only 2 bytes of the packet */
    const uint8_t bad[] = {40, 0, USSR_OP_SEND, 0, 37, 'x', 'y'};
    for (n = 0; n < sizeof bad; ++n) bytes[n] = bad[n];
  } else if (is(mode, "badop")) {
    const uint8_t bad[] = {2, 0, 0x7f, 0};
    for (n = 0; n < sizeof bad; ++n) bytes[n] = bad[n];
  } else if (is(mode, "random")) {
    for (n = 0; n < sizeof bytes; ++n) rng ^= rng << 13, rng ^= rng >> 17, rng ^= rng << 5, bytes[n] = (uint8_t)rng;
  } else {
    bytes[n++] = 0xff, bytes[n++] = 0xff;
    for (k = 0; k < 8; ++k) bytes[n++] = 0xee;
  }
  put(bytes, n);
  /* read until the simulator closes the link, which ends the program */
  for (;;) get(bytes, 1);
}
