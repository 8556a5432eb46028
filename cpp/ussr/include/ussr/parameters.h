// SPDX-License-Identifier: MIT
// The calibrated model parameters: the TOML files in calibration/parameters/, embedded in the core
// at build time, and overlays of them (docs/calibration.md).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "ussr/config.h"
#include "ussr/module_types.h"

namespace ussr {

/// The fields an ATRON variant word sets on top of the base parameters.
struct AtronVariant {
  std::string word;                                 ///< Variant word, e.g. "super".
  std::vector<std::pair<std::string, double>> set;  ///< (AtronParams field, value) in file order.
};

/// A named set of world settings (`<world preset="...">`), e.g. USSR's settings of the paper's runs.
struct WorldPreset {
  std::string name;                                 ///< Preset name, e.g. "ussr-ase".
  std::vector<std::pair<std::string, double>> set;  ///< (WorldConfig field, value) in file order.
};

/// Every calibrated number the models use; plain data, cheap to copy.
struct Parameters {
  WorldConfig world;                         ///< Defaults of a model's world.
  CommConfig comm;                           ///< Defaults of a model's IR and radio model.
  std::vector<Material> materials;           ///< Ground materials, in file order.
  std::vector<WorldPreset> world_presets;    ///< Named world settings ([world.preset.NAME]), in file order.
  AtronParams atron;                         ///< ATRON before variant words.
  std::vector<AtronVariant> atron_variants;  ///< What each ATRON variant word changes.
  MtranParams mtran;                         ///< M-TRAN III.
  std::vector<std::string> sources;          ///< Files the values came from (embedded ones first).

  /// Value of a parameter by its key, e.g. "atron.max_torque", "world.dt", "material.concrete.friction",
  /// "atron.variant.super.max_torque" (booleans 0 or 1); throws std::out_of_range for an unknown key.
  double get(const std::string& key) const;
  /// Set a parameter by its key (checked against the field's range); throws std::out_of_range for an
  /// unknown key and std::invalid_argument for a value outside the field's range.
  void set(const std::string& key, double value);
  /// Every key get() accepts, in file order (variant keys only for the fields a variant sets).
  std::vector<std::string> keys() const;
};

/// The parameters embedded at build time from calibration/parameters/*.toml (loaded once).
const Parameters& default_parameters();

/// The embedded parameter files as (path relative to the repository, text), for reports.
std::vector<std::pair<std::string, std::string>> embedded_parameter_files();

/// Overlay TOML text onto base: the keys the text gives replace base's; name is used in errors.
/// Throws DescriptionError with the file and line of a syntax error, unknown key or bad value.
Parameters parse_parameters(const std::string& text, const std::string& name, const Parameters& base);

/// Overlay a TOML file onto base (see parse_parameters); throws DescriptionError if unreadable.
Parameters load_parameters(const std::string& path, const Parameters& base);

/// Look up a ground material by name (any case) in a table; throws std::invalid_argument listing the names.
Material material_by_name(const std::string& name, const std::vector<Material>& table);

/// Set the fields of the named world preset on w; throws std::invalid_argument listing the presets.
void apply_world_preset(WorldConfig& w, const std::string& name, const Parameters& params);

/// Set the fields a variant word names on ATRON parameters.
void apply_atron_variant(AtronParams& atron, const AtronVariant& variant);

/// Parse a type string with these parameters (see parse_module_type(text, legacy)).
ModuleType parse_module_type(const std::string& text, bool legacy, const Parameters& params);

/// One numeric field of a parameter set, as listed in ussr/parameter_fields.h.
struct FieldInfo {
  std::string key;   ///< Full key, e.g. "world.dt", "atron.max_torque".
  std::string type;  ///< "double", "int" or "bool".
  double lo = 0;     ///< Least value (-infinity: unbounded).
  double hi = 0;     ///< Greatest value (infinity: unbounded).
  std::string unit;  ///< Unit, "-" if none.
  std::string doc;   ///< What it is.
};

/// Every field of the world, comm, atron and mtran sections, in table order.
std::vector<FieldInfo> parameter_fields();

/// The calibrated defaults: default_parameters()'s world, comm, ATRON and M-TRAN parameters.
const WorldConfig& default_world_config();
const CommConfig& default_comm_config();
const AtronParams& default_atron_params();
const MtranParams& default_mtran_params();

/// Set a numeric field by its name (e.g. "dt"), checked against its range; throws std::out_of_range
/// for an unknown name and std::invalid_argument for a value outside the range.
void set_field(WorldConfig& w, const std::string& name, double value);
void set_field(CommConfig& c, const std::string& name, double value);

/// Check every numeric field against its range; throws std::invalid_argument naming the first
/// field outside it ("world.dt must be in [1e-06, 0.05] s, got 1").
void check_fields(const WorldConfig& w);
void check_fields(const CommConfig& c);

}  // namespace ussr
