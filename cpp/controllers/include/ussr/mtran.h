/* SPDX-License-Identifier: MIT */
/* The M-TRAN III controller API: two joints (0 turns the north block, 1 the south block, each
 * limited to -90..90 degrees from straight; a positive angle turns that block's end face towards
 * the link's +z), six connectors (0..2 on the north block, male; 3..5 on the south block,
 * female: end face, side face -y, side face +y), tilt of the link and proximity. Commands are
 * queued and take effect at the next physics step; getters return the last tick's values, so a
 * getter right after a command still shows the old state. Every command returns USSR_OK,
 * USSR_E_ARG, USSR_E_FAMILY (not an M-TRAN) or USSR_E_CLOSED (no session). */
#ifndef USSR_MTRAN_H
#define USSR_MTRAN_H

#include <stdint.h>

#include "ussr.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MTRAN_CONNECTORS 6 /* connectors 0..2 on the north block (male), 3..5 on the south block (female) */
#define MTRAN_JOINTS 2     /* joint 0 turns the north block, joint 1 the south block */
#define MTRAN_LIMIT_DEG 90 /* each joint's range: -90..90 degrees from straight */

/* ---- joints: commands ------------------------------------------------------------------- */

/// Rotate joint j (0 or 1) to deg [degrees, -90..90, else USSR_E_ARG].
int8_t mtran_rotate_to_deg(uint8_t j, int16_t deg);
/// Rotate joint j (0 or 1) to rad [rad, -pi/2..pi/2, else USSR_E_ARG].
int8_t mtran_rotate_to_rad(uint8_t j, float rad);
/// Rotate joint j (0 or 1) to 0 degrees (the module straight).
int8_t mtran_home(uint8_t j);
/// Rotate joint j continuously at speed [fraction of the maximum speed, -1..1, else USSR_E_ARG];
/// it stops at the end of its range.
int8_t mtran_rotate_continuous(uint8_t j, float speed);
/// Stop joint j and hold it where it is.
int8_t mtran_stop(uint8_t j);

/* ---- joints: state (last tick) ----------------------------------------------------------- */

/// The angle of joint j [degrees, -90..90, rounded]; 0 for a joint that does not exist.
int16_t mtran_angle_deg(uint8_t j);
/// The angle of joint j [rad, -pi/2..pi/2]; 0 for a joint that does not exist.
float mtran_angle_rad(uint8_t j);
/// The speed of joint j [rad/s]; 0 for a joint that does not exist.
float mtran_speed(uint8_t j);
/// Whether joint j is moving under a command (a position move clears it on arrival, a continuous
/// rotation at the end of the range); returns 1 or 0.
uint8_t mtran_is_rotating(uint8_t j);
/// Sleep until both joints have stopped and no latch moves (at least one step after a motion
/// command), running the message handler meanwhile; returns USSR_OK, USSR_WOKEN if the handler
/// called ussr_wake, USSR_E_TIMEOUT after timeout [ms] (USSR_FOREVER: none) or USSR_E_BUSY inside
/// the handler.
int8_t mtran_wait_idle(uint32_t timeout);

/* ---- connectors ---------------------------------------------------------------------------- */

/// Whether connector c is male (0..2, on the north block) and so can latch and unlatch; returns 1
/// or 0.
uint8_t mtran_is_male(uint8_t c);
/// Start latching male connector c onto a nearby female one (takes seconds); USSR_E_ARG if c is
/// not 0..2.
int8_t mtran_connect(uint8_t c);
/// Start unlatching male connector c (takes seconds); USSR_E_ARG if c is not 0..2.
int8_t mtran_disconnect(uint8_t c);
/// Whether connector c is connected to another module; returns 1 or 0.
uint8_t mtran_is_connected(uint8_t c);
/// Whether the latch of connector c is connecting or disconnecting; returns 1 or 0.
uint8_t mtran_is_latch_busy(uint8_t c);
/// Whether another connector is within reach of connector c or connected to it (so IR channel c
/// has a receiver); returns 1 or 0.
uint8_t mtran_is_nearby(uint8_t c);

/* ---- sensors (last tick) ------------------------------------------------------------------- */

/// The tilt of the link's x axis (along the module) above the horizontal [degrees].
int8_t mtran_tilt_x(void);
/// The tilt of the link's y axis (along joint 0's axis) above the horizontal [degrees].
int8_t mtran_tilt_y(void);
/// The tilt of the link's z axis above the horizontal [degrees].
int8_t mtran_tilt_z(void);
/// The proximity reading of connector c [0 nothing .. 255 touching]; the first call turns the
/// sensor on and reads 0 until the next tick.
uint8_t mtran_proximity(uint8_t c);

#ifdef __cplusplus
}
#endif

#endif /* USSR_MTRAN_H */
