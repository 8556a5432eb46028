// SPDX-License-Identifier: MIT
// The one list of every calibrated number: each parameter set is an X-macro of its numeric fields,
// X(type, name, lo, hi, unit, doc), with the closed range [lo, hi] a value must lie in (kUnbounded: no
// bound). It is expanded into the structs (config.h, module_types.h), the TOML loader and the
// <world>/<comm> attributes (parameters.cpp, description.cpp), the Python bindings and, through
// Parameters.fields(), the type stub and docs/parameters.md (scripts/generate_parameter_docs.py).
// The values themselves live in calibration/parameters/*.toml, one per field. A new field: a row
// here and its value there.
#pragma once
#include <limits>

namespace ussr {
/// No bound on this side of a field's range.
constexpr double kUnbounded = std::numeric_limits<double>::infinity();
/// direct_max_rows that makes every island direct (`<world solver="direct">`).
constexpr int kDirectAlways = 100000;
}  // namespace ussr

/// WorldConfig (calibration/parameters/world.toml [world]).
#define USSR_WORLD_FIELDS(X)                                                                                        \
  X(double, dt, 1e-6, 0.05, "s", "Physics step.")                                                                   \
  X(int, solver_iterations, 1, 1000, "-", "Least QuickStep iterations, for islands solved iteratively.")            \
  X(double, iterations_per_row, 0, 10, "-",                                                                         \
    "QuickStep iterations per constraint row of the largest such island, if more than solver_iterations.")          \
  X(int, direct_max_rows, 0, kDirectAlways, "-",                                                                    \
    "Islands with at most this many constraint rows use ODE's direct solver (dWorldStep); 0: QuickStep only.")      \
  X(double, solver_sor, 0.1, 2, "-", "QuickStep successive over-relaxation factor.")                                \
  X(double, erp, 0, 1, "-", "Global error reduction parameter.")                                                    \
  X(double, cfm, 0, 1, "-", "Global constraint force mixing.")                                                      \
  X(double, gravity, -1000, 1000, "m/s^2", "Gravity magnitude along -z.")                                           \
  X(double, module_friction, 0, kUnbounded, "-", "Coulomb friction between parts of different modules.")            \
  X(double, linear_damping, 0, 1, "-", "ODE linear damping scale per step.")                                        \
  X(double, angular_damping, 0, 1, "-", "ODE angular damping scale per step.")                                      \
  X(double, linear_velocity_factor, 0, 1, "-",                                                                      \
    "Every body's linear velocity times this after each step (USSR's world damping; 1: off).")                      \
  X(double, angular_velocity_factor, 0, 1, "-", "The same for angular velocity (1: off).")                          \
  X(int, max_contacts, 1, 16, "-", "Contact points per colliding geom pair.")                                       \
  X(double, contact_surface_layer, 0, 0.01, "m", "Depth a contact may sink before it pushes back.")                 \
  X(double, infer_range, 0, 1, "m",                                                                                 \
    "Modules farther apart in the description are not checked for initial connections.")                            \
  X(double, infer_tolerance, 0, 0.05, "m", "Male and female connectors closer than this at the start are latched.") \
  X(double, partner_range, 0, 1, "m",                                                                               \
    "Modules whose centres are farther apart are not searched for a connector's mating partner.")                   \
  X(double, proximity_backoff, 0, 0.05, "m",                                                                        \
    "A proximity ray starts this far inside the connector, so that a touching surface reads 0.")

/// CommConfig (calibration/parameters/world.toml [comm]).
#define USSR_COMM_FIELDS(X)                                                                                     \
  X(double, ir_range, 0, 1, "m", "Largest distance between facing connectors that still hear each other.")      \
  X(double, ir_cone_deg, 0, 360, "deg", "Full opening angle: connector normals within half of it from facing.") \
  X(double, baud, 1, kUnbounded, "bit/s", "Bit rate of every channel.")                                         \
  X(int, bits_per_byte, 1, 64, "-", "Bits on the line per payload byte (start, 8 data, stop).")                 \
  X(int, tx_queue_bytes, 1, 65535, "bytes",                                                                     \
    "Transmit queue of a channel; a packet that would overflow it is dropped.")                                 \
  X(int, rx_packets, 1, 25, "packets", "Receive buffer of a channel; packets beyond it are dropped.")           \
  X(double, ir_loss, 0, 1, "-", "Default probability that a received IR packet is lost.")                       \
  X(double, radio_loss, 0, 1, "-", "Probability that a received radio packet is lost.")                         \
  X(bool, radio, 0, 1, "-", "Modules have the broadcast radio.")

/// JointServoParams: the motor of every joint type (in [atron] and [mtran]).
#define USSR_SERVO_FIELDS(X)                                                                                \
  X(double, max_speed, 0, kUnbounded, "rad/s", "Joint speed cap.")                                          \
  X(double, max_torque, 0, kUnbounded, "N m", "Motor torque cap (ODE FMax).")                               \
  X(double, brake_tolerance, 0, 1, "-", "Overspeed before braking engages, fraction of max_speed.")         \
  X(double, kp, 0, kUnbounded, "-", "Position gain [speed fraction per turn of error].")                    \
  X(double, hold_threshold, 0, 0.5, "turns", "Position error counted as reached.")                          \
  X(double, hold_gain, 0, kUnbounded, "1/s", "Servo gain while holding an angle [rad/s per rad of error].") \
  X(bool, rigid_hold, 0, 1, "-", "A joint that is not moving makes its two parts one rigid body.")

/// ConnectorParams: the latch and alignment of every connector type (in [atron] and [mtran]).
#define USSR_CONNECTOR_FIELDS(X)                                                         \
  X(double, connect_time, 0, kUnbounded, "s", "Alignment period before a latch closes.") \
  X(double, disconnect_time, 0, kUnbounded, "s", "Delay before a latch opens.")          \
  X(double, connect_distance, 0, 0.25, "m", "Max distance of a mating connector.")       \
  X(double, align_force, 0, kUnbounded, "N", "Alignment force per point pair.")          \
  X(double, align_capture, 0, 0.25, "m", "Distance within which alignment pulls.")       \
  X(double, align_tolerance, 0, 0.25, "m", "Point distance counted as aligned.")         \
  X(double, align_depth, 0, 0.05, "m", "Second alignment point of a pair, this far inside along the normal.")

/// AtronParams' own fields (calibration/parameters/atron.toml [atron]), besides servo and connector.
#define USSR_ATRON_FIELDS(X)                                                                       \
  X(double, mass, 1e-6, kUnbounded, "kg", "Whole module.")                                         \
  X(double, radius, 1e-3, 1, "m", "Hemisphere radius.")                                            \
  X(double, pole_height, 1e-3, 1, "m", "Distance from the equator plane to each pole.")            \
  X(double, brake_torque, 0, kUnbounded, "N m", "Torque used when braking towards a lower speed.") \
  X(double, ring_scale, 0.1, 10, "-", "Radius scale of the north half (rubberRing: 1.05).")        \
  X(double, south_scale, 0.1, 10, "-", "Radius scale of the south half (rubberRing: 0.95).")       \
  X(double, friction_scale, 0, kUnbounded, "-", "Ground friction multiplier (smooth: glass).")     \
  X(double, limit_deg, 0, 90, "deg", "Joint range either side of the initial angle; 0: unlimited.")

/// MtranParams' own fields (calibration/parameters/mtran.toml [mtran]), besides servo and connector
/// (max_torque is also the braking torque).
#define USSR_MTRAN_FIELDS(X)                                                                                          \
  X(double, block_mass, 1e-6, kUnbounded, "kg", "Each of the two blocks (shell, latches, electronics, battery).")     \
  X(double, link_mass, 1e-6, kUnbounded, "kg", "The centre link (frame and gear heads).")                             \
  X(double, size, 1e-3, 1, "m", "Block edge: half cube of size x size/2 x size plus half cylinder of diameter size.") \
  X(double, axis_distance, 1e-3, 1, "m", "Between the two joint axes.")                                               \
  X(int, cylinder_facets, 2, 256, "-", "Flat facets of each half cylinder in the collision shape.")                   \
  X(double, limit_deg, 1e-3, 90, "deg", "Range of each joint either side of straight.")                               \
  X(bool, link_block_inertia, 0, 1, "-",                                                                              \
    "The link's mass spread like a solid as wide as the blocks (else the bar's own).")

/// Expands a field row into a value-initialised member (the numbers come from the TOML files).
#define USSR_DECLARE_FIELD(type, name, lo, hi, unit, doc) type name{};
