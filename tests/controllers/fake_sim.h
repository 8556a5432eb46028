/* SPDX-License-Identifier: MIT */
/* A scripted fake simulator for host tests of the controller SDK: it listens on a socket, starts
 * a controller (a forked function or an executable), and lets the test send simulator frames and
 * check the controller's frames, byte by byte or decoded (every frame through the protocol's codec). Every wait has a
 * timeout, so a test never hangs. */
#ifndef USSR_TEST_FAKE_SIM_H
#define USSR_TEST_FAKE_SIM_H

#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>

#include "check.h"
#include "protocol.h"

extern int fake_failures;

#define CHECK(cond) CHECK_INTO(fake_failures, "CHECK", cond)

/** One fake simulator with one controller. */
typedef struct {
  int listen_fd;  /* listening socket */
  int fd;         /* the accepted controller connection, or -1 */
  pid_t child;    /* controller process, or -1 */
  char spec[160]; /* the USSR_SOCKET value for the controller */
  char path[108]; /* Unix socket path, or empty for TCP */
} FakeSim;

/** One received frame. */
typedef struct {
  uint8_t op;                   /* opcode */
  uint16_t size;                /* payload bytes */
  uint8_t data[USSR_MAX_FRAME]; /* payload */
} FakeFrame;

/** The fields of an ATRON sensor block. */
typedef struct {
  float angle, speed;                      /* [rad], [rad/s] */
  uint8_t flags, connected, latch, nearby; /* USSR_ATRON_ROTATING; connector masks */
  int8_t tilt[3];                          /* [deg] */
  uint8_t with_proximity;                  /* append proximity[] */
  uint8_t proximity[8];
} FakeAtron;

/** The fields of an M-TRAN sensor block. */
typedef struct {
  float angle[2], speed[2];                /* per joint [rad], [rad/s] */
  uint8_t flags, connected, latch, nearby; /* USSR_MTRAN_ROTATING_*; connector masks */
  int8_t tilt[3];                          /* [deg] */
  uint8_t with_proximity;                  /* append proximity[] */
  uint8_t proximity[6];
} FakeMtran;

/// Listen on a fresh Unix socket (tcp = 0) or on 127.0.0.1 with an ephemeral port (tcp = 1).
void fake_listen(FakeSim* s, int tcp);
/// Fork a child that runs fn with USSR_SOCKET set (and USSR_MODULE = module unless negative), then exits 0.
void fake_fork(FakeSim* s, int module, void (*fn)(void));
/// Fork and exec the controller at path with USSR_SOCKET (and USSR_MODULE unless negative) set.
void fake_exec(FakeSim* s, int module, const char* path);
/// Accept the controller's connection; returns 0, or -1 after a timeout.
int fake_accept(FakeSim* s);
/// Receive one frame within timeout_ms; returns 0, or -1 on timeout or a closed link.
int fake_recv(FakeSim* s, FakeFrame* f, int timeout_ms);
/// Receive exactly n raw bytes within timeout_ms; returns the bytes received before a timeout or close.
int fake_recv_raw(FakeSim* s, uint8_t* data, int n, int timeout_ms);
/// Send raw bytes.
void fake_send_raw(FakeSim* s, const uint8_t* data, uint16_t n);
/// Send WELCOME with these facts.
void fake_welcome(FakeSim* s, uint16_t version, uint16_t module, uint16_t count, uint32_t seed, uint32_t time,
                  uint8_t family, uint8_t connectors, const char* name, const char* args);
/// Send WELCOME with these facts and this joint count.
void fake_welcome_joints(FakeSim* s, uint16_t version, uint16_t module, uint16_t count, uint32_t seed, uint32_t time,
                         uint8_t family, uint8_t connectors, uint8_t joints, const char* name, const char* args);
/// Send TICK with an M-TRAN sensor block (a NULL block: all zero) and a packet count.
void fake_tick_mtran(FakeSim* s, uint32_t time, uint8_t packets, const FakeMtran* a);
/// Expect ROTATE_TO(joint, angle, direction); returns 0 if it came.
int fake_expect_rotate_joint(FakeSim* s, uint8_t joint, float angle, int8_t dir);
/// Send TICK with an ATRON sensor block (a NULL block: all zero) and a packet count.
void fake_tick(FakeSim* s, uint32_t time, uint8_t packets, const FakeAtron* a);
/// Send one PACKET.
void fake_packet(FakeSim* s, uint8_t channel, const void* data, uint8_t size);
/// Send BYE.
void fake_bye(FakeSim* s);
/// Expect HELLO for this module id; returns 0 if it came.
int fake_expect_hello(FakeSim* s, uint16_t module);
/// Expect the next frame to have this opcode and exactly these payload bytes; returns 0 if so.
int fake_expect(FakeSim* s, uint8_t op, const uint8_t* payload, uint16_t size, const char* what);
/// Expect SLEEP(wake, flags); returns 0 if it came.
int fake_expect_sleep(FakeSim* s, uint32_t wake, uint8_t flags);
/// Expect LOG with this text; returns 0 if it came.
int fake_expect_log(FakeSim* s, const char* text);
/// Expect ROTATE_TO(joint 0, angle, direction); returns 0 if it came.
int fake_expect_rotate_to(FakeSim* s, float angle, int8_t dir);
/// Close the connection (the controller sees the simulator hang up).
void fake_hangup(FakeSim* s);
/// Wait for the controller to end within timeout_ms: its exit code, 128 + signal, or -1 (then it is killed).
int fake_wait(FakeSim* s, int timeout_ms);
/// Close everything and remove the socket file.
void fake_close(FakeSim* s);

#endif /* USSR_TEST_FAKE_SIM_H */
