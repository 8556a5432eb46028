// SPDX-License-Identifier: MIT
// Module types and the parameters of their physical models.
#pragma once
#include <string>
#include <vector>

namespace ussr {

/// Module families the core can build.
enum class ModuleKind {
  atron,  ///< ATRON: two hemispheres on one continuous joint, eight connectors.
  mtran,  ///< M-TRAN III: two blocks on a link, two joints limited to +-90 degrees, six connectors.
};

/// Motor and connector parameters of an ATRON centre joint and its connectors.
struct AtronParams {
  double mass = 0.85;          ///< Whole module [kg] (hardware figure; USSR used 0.80).
  double radius = 0.055;       ///< Hemisphere radius [m] (110 mm diameter).
  double pole_height = 0.055;  ///< Distance from the equator plane to each pole [m].
  double max_speed = 6.283185307179586 / 6.0;  ///< Joint speed cap [rad/s] (6 s per turn).
  double max_torque = 3.0;     ///< Motor torque cap (ODE FMax) [N m].
  double brake_torque = 15.0;  ///< Torque used when braking towards a lower speed [N m].
  double brake_tolerance = 0.05;  ///< Overspeed before braking engages, fraction of max_speed [-].
  double kp = 150.0;           ///< Position gain [speed fraction per turn of error] (USSR 50; see docs/decisions.md).
  double hold_threshold = 0.001;  ///< Position error counted as reached [turns].
  double hold_gain = 20.0;        ///< Servo gain while holding an angle [rad/s per rad of error].
  double connect_time = 3.0;      ///< Alignment period before a latch closes [s].
  double disconnect_time = 2.0;   ///< Delay before a latch opens [s].
  double connect_distance = 0.03; ///< Max distance of a mating connector [m].
  double align_force = 10.0;      ///< Alignment force per point pair [N].
  double align_capture = 0.02;    ///< Distance within which alignment pulls [m].
  double align_tolerance = 0.01;  ///< Point distance counted as aligned [m].
  double ring_scale = 1.0;        ///< Radius scale of the north half (rubberRing: 1.05) [-].
  double south_scale = 1.0;       ///< Radius scale of the south half (rubberRing: 0.95) [-].
  double friction_scale = 1.0;    ///< Ground friction multiplier (smooth: glass) [-].
  double limit_deg = 0.0;         ///< Joint range either side of the initial angle, in [0, 90] [deg]; 0 = unlimited (word `limited`: 90).
};

/// Geometry, mass, motors and connectors of an M-TRAN III module (docs/decisions.md gives the reasons).
struct MtranParams {
  double block_mass = 0.18;     ///< Each of the two blocks (shell, latches, electronics, battery) [kg].
  double link_mass = 0.06;      ///< The centre link (frame and gear heads) [kg]; 2 blocks + link = 0.42 kg.
  double size = 0.065;          ///< Block edge: half cube of size x size/2 x size plus half cylinder of diameter size [m].
  double axis_distance = 0.065; ///< Between the two joint axes (hardware envelope 65 x 65 x 130 mm; USSR used 0.075) [m].
  int cylinder_facets = 12;     ///< Flat facets of each half cylinder in the collision shape [-].
  double limit_deg = 90.0;      ///< Range of each joint either side of straight [deg].
  double max_speed = 1.5707963267948966;  ///< Joint speed cap, 90 deg/s (USSR) [rad/s].
  double max_torque = 8.0;      ///< Motor torque cap (USSR) [N m].
  double brake_tolerance = 0.05;  ///< Overspeed before braking engages, fraction of max_speed [-].
  double kp = 40.0;             ///< Position gain [speed fraction per turn of error].
  double hold_threshold = 0.0005;  ///< Position error counted as reached (USSR's 0.001 of the 180 degree range) [turns].
  double hold_gain = 20.0;      ///< Servo gain while holding an angle [rad/s per rad of error].
  double connect_time = 3.0;    ///< Alignment period before a latch closes [s].
  double disconnect_time = 2.0; ///< Delay before a latch opens [s].
  double connect_distance = 0.03;  ///< Max distance of a mating connector [m].
  double align_force = 10.0;    ///< Alignment force per point pair [N].
  double align_capture = 0.03;  ///< Distance within which alignment pulls (USSR M-TRAN) [m].
  double align_tolerance = 0.005;  ///< Point distance counted as aligned (USSR M-TRAN) [m].
};

/// A parsed module type string such as "ATRON realistic rubberRing".
struct ModuleType {
  ModuleKind kind = ModuleKind::atron;
  std::string text;                 ///< The type string as written.
  std::vector<std::string> words;   ///< Variant words after the family name.
  AtronParams atron;                ///< ATRON parameters after applying the variant words.
  MtranParams mtran;                ///< M-TRAN parameters (kind == mtran).
  bool radio = false;               ///< Has a radio (channel 8).
  bool half_duplex = false;         ///< IR receivers refuse packets while sending.
};

/// Parse a type string; throws std::invalid_argument listing the known types and words.
/// With legacy = true a plain "ATRON" means USSR's unrealistic default motor (500 N m, 4 rad/s).
ModuleType parse_module_type(const std::string& text, bool legacy = false);

/// Family names and variant words accepted by parse_module_type, for help texts.
std::vector<std::string> known_module_types();

/// ATRON lattice unit [m]; neighbour centres are unit * sqrt(2) apart.
constexpr double kAtronUnit = 0.08;

/// M-TRAN lattice cell [m]: a cubic lattice whose cells each hold one block (a module fills two).
constexpr double kMtranCell = 0.065;

}  // namespace ussr
