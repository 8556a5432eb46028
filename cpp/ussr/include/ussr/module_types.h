// SPDX-License-Identifier: MIT
// Module types and the parameters of their physical models.
#pragma once
#include <string>
#include <vector>

#include "ussr/parameter_fields.h"

namespace ussr {

/// Module families the core can build.
enum class ModuleKind {
  atron,  ///< ATRON: two hemispheres on one continuous joint, eight connectors.
  mtran,  ///< M-TRAN III: two blocks on a link, two joints limited to +-90 degrees, six connectors.
};

/// The motor parameters every joint type shares: USSR_SERVO_FIELDS (ussr/parameter_fields.h).
struct JointServoParams {
  USSR_SERVO_FIELDS(USSR_DECLARE_FIELD)
};

/// The latch and alignment parameters every connector type shares: USSR_CONNECTOR_FIELDS.
struct ConnectorParams {
  USSR_CONNECTOR_FIELDS(USSR_DECLARE_FIELD)
};

/// Geometry, mass, motor and connector parameters of an ATRON module: USSR_ATRON_FIELDS and the
/// servo and connector fields. All zeros when value-initialised; default_atron_params() gives the
/// calibrated ones (calibration/parameters/atron.toml).
struct AtronParams : JointServoParams, ConnectorParams {
  USSR_ATRON_FIELDS(USSR_DECLARE_FIELD)
};

/// Geometry, mass, motors and connectors of an M-TRAN III module: USSR_MTRAN_FIELDS and the servo
/// and connector fields. All zeros when value-initialised; default_mtran_params() gives the
/// calibrated ones (calibration/parameters/mtran.toml).
struct MtranParams : JointServoParams, ConnectorParams {
  USSR_MTRAN_FIELDS(USSR_DECLARE_FIELD)
};

/// A parsed module type string such as "ATRON realistic rubberRing".
struct ModuleType {
  ModuleKind kind = ModuleKind::atron;
  std::string text;                ///< The type string as written.
  std::vector<std::string> words;  ///< Variant words after the family name.
  AtronParams atron;               ///< ATRON parameters after applying the variant words.
  MtranParams mtran;               ///< M-TRAN parameters (kind == mtran).
  bool radio = false;              ///< Has a radio (channel 8).
  bool half_duplex = false;        ///< IR receivers refuse packets while sending.
};

/// Parse a type string with default_parameters(); throws std::invalid_argument listing the known types
/// and words. With legacy = true a plain "ATRON" means USSR's unrealistic default motor (the `plain` word).
ModuleType parse_module_type(const std::string& text, bool legacy = false);

/// ATRON variant words accepted by parse_module_type.
const std::vector<std::string>& atron_variant_words();

/// Family names and variant words accepted by parse_module_type, for help texts.
std::vector<std::string> known_module_types();

/// ATRON lattice unit [m]; neighbour centres are unit * sqrt(2) apart.
constexpr double kAtronUnit = 0.08;

/// M-TRAN lattice cell [m]: a cubic lattice whose cells each hold one block (a module fills two).
constexpr double kMtranCell = 0.065;

}  // namespace ussr
