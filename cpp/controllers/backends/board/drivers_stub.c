/* SPDX-License-Identifier: MIT */
/* STUB DRIVERS: placeholders for a module's hardware, used by the local transport until a lab
 * writes the real ones. Each function says what the real driver must do; the stub keeps just
 * enough state that controllers run (a joint "arrives" at once, latches close at once, nothing
 * is ever received). docs/firmware.md ("Filling in the drivers") lists the ATRON parts.
 *
 * Build-time settings (-D...): USSR_BOARD_FAMILY (1 ATRON, 2 M-TRAN; default 1),
 * USSR_BOARD_MODULE_ID, USSR_BOARD_MODULE_COUNT, USSR_BOARD_SEED, USSR_BOARD_ARGS ("key=value ..."). */
#include "board.h"
#include "protocol.h"

#ifndef USSR_BOARD_FAMILY
#define USSR_BOARD_FAMILY USSR_FAMILY_ATRON
#endif
#ifndef USSR_BOARD_MODULE_ID
#define USSR_BOARD_MODULE_ID 0
#endif
#ifndef USSR_BOARD_MODULE_COUNT
#define USSR_BOARD_MODULE_COUNT 1
#endif
#ifndef USSR_BOARD_SEED
#define USSR_BOARD_SEED 1u
#endif
#ifndef USSR_BOARD_ARGS
#define USSR_BOARD_ARGS ""
#endif

static BoardSensors now; /* what the stub sensors report */
static float speed[2];   /* continuous speed per joint (0: holding a position) */

void board_drivers_init(void) {
  /* REAL DRIVER: power up the motor driver, latch motors, IR transceivers and the tilt sensor;
   * read the joint's absolute angle sensor so the first TICK is right */
  uint8_t k;
  for (k = 0; k < 2; ++k) now.angle[k] = now.speed[k] = speed[k] = 0.0f;
}

void board_identity(BoardIdentity* id) {
  /* REAL DRIVER: a module's index, count and seed usually live in EEPROM (written when the robot
   * is assembled); the arguments could too */
  id->module_id = USSR_BOARD_MODULE_ID;
  id->module_count = USSR_BOARD_MODULE_COUNT;
  id->seed = USSR_BOARD_SEED;
  id->family = USSR_BOARD_FAMILY;
  id->connectors = USSR_BOARD_FAMILY == USSR_FAMILY_MTRAN ? 6 : 8;
  id->joints = USSR_BOARD_FAMILY == USSR_FAMILY_MTRAN ? 2 : 1;
  id->name = USSR_BOARD_FAMILY == USSR_FAMILY_MTRAN ? "mtran" : "atron";
  id->args = USSR_BOARD_ARGS;
}

void board_joint_rotate_to(uint8_t j, float angle, int8_t dir) {
  /* REAL DRIVER: start the position loop of joint j towards angle (ATRON: the centre motor,
   * continuous rotation, the way dir says; M-TRAN: a servo limited to -pi/2..pi/2) */
  (void)dir;
  if (j >= 2) return;
  speed[j] = 0.0f, now.angle[j] = angle;
  now.rotating &= (uint8_t)~(1u << j);
}

void board_joint_rotate_continuous(uint8_t j, float fraction) {
  /* REAL DRIVER: run joint j's motor at fraction of its top speed (ATRON: 2 pi / 6 rad/s) */
  if (j >= 2) return;
  speed[j] = fraction;
  if (fraction != 0.0f)
    now.rotating |= (uint8_t)(1u << j);
  else
    now.rotating &= (uint8_t)~(1u << j);
}

void board_joint_stop(uint8_t j) {
  /* REAL DRIVER: brake joint j and hold where it is */
  board_joint_rotate_continuous(j, 0.0f);
}

void board_latch(uint8_t c, uint8_t close) {
  /* REAL DRIVER: drive connector c's hooks (ATRON: male connectors 0, 2, 4, 6 only); report
   * latch_moving until the end switches say it is done */
  if (c >= 8) return;
  if (close)
    now.connected |= (uint8_t)(1u << c);
  else
    now.connected &= (uint8_t)~(1u << c);
}

void board_send(uint8_t channel, const uint8_t* data, uint8_t size) {
  /* REAL DRIVER: queue the bytes on connector channel's IR transmitter (or the radio for
   * USSR_CHANNEL_RADIO); the stub has no neighbours, so the packet is lost */
  (void)channel, (void)data, (void)size;
}

uint8_t board_packets_waiting(void) {
  /* REAL DRIVER: packets the IR/radio receive interrupts have framed and queued */
  return 0;
}

uint8_t board_receive(uint8_t* channel, uint8_t* data) {
  /* REAL DRIVER: pop the oldest queued packet */
  (void)data;
  *channel = 0;
  return 0;
}

void board_sensors(BoardSensors* s) {
  /* REAL DRIVER: joint angle and speed from the absolute angle sensor, connector states from
   * the latch end switches, nearby from IR proximity, tilt from the accelerometer */
  *s = now;
}
