/* SPDX-License-Identifier: MIT */
/* The ATRON controller API: the centre joint, the eight connectors (even = male), tilt and
 * proximity. Angles are those the simulator reports for the joint (the south hemisphere relative to
 * the north one, about the module's local +z).
 * Commands are queued and take effect at the next physics step; getters return the last tick's
 * values, so a getter right after a command still shows the old state. Every command returns
 * USSR_OK, USSR_E_ARG, USSR_E_FAMILY (not an ATRON) or USSR_E_CLOSED (no session). */
#ifndef USSR_ATRON_H
#define USSR_ATRON_H

#include <stdint.h>

#include "ussr.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ATRON_CONNECTORS 8 /* connectors 0..3 on the north hemisphere, 4..7 on the south */

/* ---- centre joint: commands --------------------------------------------------------------- */

/// Rotate to the next quadrant (multiple of 90 degrees) from the one nearest the current angle, in
/// direction dir (> 0 positive, < 0 negative; 0 is USSR_E_ARG).
int8_t atron_rotate(int8_t dir);
/// Rotate by deg degrees from the current angle, the way its sign says (|deg| < 360, else
/// USSR_E_ARG).
int8_t atron_rotate_degrees(int16_t deg);
/// Rotate to the absolute angle deg [degrees, any value, taken modulo 360] the shortest way.
int8_t atron_rotate_to_deg(int16_t deg);
/// Rotate to the absolute angle deg [degrees] in direction dir (0 shortest, > 0 positive, < 0
/// negative).
int8_t atron_rotate_to_deg_dir(int16_t deg, int8_t dir);
/// Rotate to the absolute angle rad [rad, any finite value] in direction dir (0 shortest, > 0
/// positive, < 0 negative).
int8_t atron_rotate_to_rad(float rad, int8_t dir);
/// Rotate to 0 degrees the shortest way.
int8_t atron_home(void);
/// Rotate continuously at speed [fraction of the maximum speed, -1..1]; outside that range is
/// USSR_E_ARG.
int8_t atron_rotate_continuous(float speed);
/// Stop the joint and hold it where it is.
int8_t atron_stop(void);

/* ---- centre joint: state (last tick) ------------------------------------------------------- */

/// The joint angle [degrees, 0..359, rounded].
int16_t atron_angle_deg(void);
/// The joint angle [rad, (-pi, pi]].
float atron_angle_rad(void);
/// The quadrant nearest the joint angle: 0..3 for 0, 90, 180, 270 degrees.
uint8_t atron_quadrant(void);
/// The joint speed [rad/s].
float atron_speed(void);
/// Whether the joint is moving under a command (a position move clears it on arrival); returns 1 or
/// 0.
uint8_t atron_is_rotating(void);
/// Sleep until the joint has stopped and no latch moves (at least one step after a motion command),
/// running the message handler meanwhile; returns USSR_OK, USSR_WOKEN if the handler called
/// ussr_wake, USSR_E_TIMEOUT after timeout [ms] (USSR_FOREVER: none) or USSR_E_BUSY inside the
/// handler.
int8_t atron_wait_idle(uint32_t timeout);

/* ---- connectors ---------------------------------------------------------------------------- */

/// Whether connector c is male (even) and so can latch and unlatch; returns 1 or 0.
uint8_t atron_is_male(uint8_t c);
/// Start latching male connector c onto a nearby female one (takes seconds); USSR_E_ARG if c is odd
/// or >= 8.
int8_t atron_connect(uint8_t c);
/// Start unlatching male connector c (takes seconds); USSR_E_ARG if c is odd or >= 8.
int8_t atron_disconnect(uint8_t c);
/// Whether connector c is connected to another module; returns 1 or 0.
uint8_t atron_is_connected(uint8_t c);
/// Whether the latch of connector c is connecting or disconnecting; returns 1 or 0.
uint8_t atron_is_latch_busy(uint8_t c);
/// Whether another connector is within reach of connector c or connected to it (so IR channel c has
/// a receiver); returns 1 or 0.
uint8_t atron_is_nearby(uint8_t c);

/* ---- sensors (last tick) ------------------------------------------------------------------- */

/// The tilt about the x axis [degrees].
int8_t atron_tilt_x(void);
/// The tilt about the y axis [degrees].
int8_t atron_tilt_y(void);
/// The tilt about the z axis [degrees].
int8_t atron_tilt_z(void);
/// The proximity reading of connector c [0 nothing .. 255 touching]; the first call turns the
/// sensor on and reads 0 until the next tick.
uint8_t atron_proximity(uint8_t c);

#ifdef __cplusplus
}
#endif

#endif /* USSR_ATRON_H */
