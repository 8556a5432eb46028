/* SPDX-License-Identifier: MIT */
/* The board layer under the SDK on a microcontroller: what the two board transports need.
 *
 *   transport_link.c   the SDK speaks protocol v1 over the link UART to a simulator (firmware in
 *                      the loop under simavr, or a module tethered to a PC); time comes from TICK
 *   transport_local.c  the SDK runs the module itself: commands go to the drivers below, TICKs
 *                      are made from the ms clock and the sensor drivers
 *
 * Each MCU directory (backends/atmega128, backends/cortex-m3) implements the HAL part; the driver
 * part is the module's hardware and is stubbed in drivers_stub.c (see docs/firmware.md, "Filling
 * in the drivers"). Not installed as a public header: board code only. */
#ifndef USSR_BOARD_H
#define USSR_BOARD_H

#include <stdint.h>

#include "transport.h"

/* ---- HAL: one per MCU ---------------------------------------------------------------------- */

/// Set up the clock tree, the link and console UARTs and interrupts; the ms clock stays off.
void board_init(void);
/// Send one byte on the link UART (waits while its transmit register is full).
void board_link_put(uint8_t b);
/// Receive one byte from the link UART, idling the CPU until one arrives.
uint8_t board_link_get(void);
/// Wait until every byte given to board_link_put has left the link UART.
void board_link_drain(void);
/// Write text on the console UART (diagnostics and, in the local transport, LOG lines).
void board_console_write(const char* text);
/// Start the 1 kHz ms clock (the local transport's time).
void board_clock_start(void);
/// Milliseconds since board_clock_start [ms].
uint32_t board_millis(void);
/// Idle the CPU until the next interrupt (a clock tick, a byte, a driver event).
void board_idle(void);
/// Stop for good with an exit code (USSR_EXIT_*): interrupts off, CPU asleep. Under simavr this
/// ends the run and the bridge exits with the code; on a module it halts until reset.
USSR_NORETURN void board_halt(uint8_t code);

/* ---- drivers: the module's hardware (drivers_stub.c until a lab fills them in) ------------ */

/** What the sensor drivers read at one instant (the TICK sensor block, protocol.h). */
typedef struct {
  float angle[2];       /* joint angles [rad]; ATRON uses joint 0 only */
  float speed[2];       /* joint speeds [rad/s] */
  uint8_t rotating;     /* bit j: joint j moves under a command */
  uint8_t connected;    /* bit c: connector c is latched to a neighbour */
  uint8_t latch_moving; /* bit c: connector c's latch is opening or closing */
  uint8_t nearby;       /* bit c: a neighbour's connector is within reach of c */
  int8_t tilt[3];       /* tilt of the x, y, z axes above the horizontal [deg] */
  uint8_t proximity[8]; /* per connector, 0 nothing .. 255 touching */
} BoardSensors;

/** Who this module is (the WELCOME facts a simulator would give). */
typedef struct {
  uint16_t module_id;    /* this module's index in the robot */
  uint16_t module_count; /* modules in the robot */
  uint32_t seed;         /* random seed (0: none known) */
  uint8_t family;        /* USSR_FAMILY_ATRON or USSR_FAMILY_MTRAN */
  uint8_t connectors;    /* connector count (IR channels) */
  uint8_t joints;        /* joint count */
  const char* name;      /* module name (at most USSR_MAX_NAME bytes used) */
  const char* args;      /* controller arguments (at most USSR_MAX_ARGS bytes used) */
} BoardIdentity;

/// Start the drivers (motor, latches, IR, sensors).
void board_drivers_init(void);
/// Fill in who this module is.
void board_identity(BoardIdentity* id);
/// Turn joint j to angle [rad] (dir 0 shortest, 1 positive, -1 negative), then hold.
void board_joint_rotate_to(uint8_t j, float angle, int8_t dir);
/// Turn joint j continuously at speed [fraction of the maximum, -1..1].
void board_joint_rotate_continuous(uint8_t j, float speed);
/// Stop joint j and hold it.
void board_joint_stop(uint8_t j);
/// Start closing (close = 1) or opening (0) the latch of connector c.
void board_latch(uint8_t c, uint8_t close);
/// Start sending size bytes on channel (a connector's IR, or USSR_CHANNEL_RADIO).
void board_send(uint8_t channel, const uint8_t* data, uint8_t size);
/// Inbound packets waiting to be read.
uint8_t board_packets_waiting(void);
/// Take the oldest inbound packet: its channel and up to USSR_MAX_PACKET bytes; returns its size.
uint8_t board_receive(uint8_t* channel, uint8_t* data);
/// Read every sensor now.
void board_sensors(BoardSensors* s);

#endif /* USSR_BOARD_H */
