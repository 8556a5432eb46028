// SPDX-License-Identifier: MIT
// Internal: readers for USSR's <MODULES> robot files and <SIMULATION> files (y-up, converted to z-up).
#pragma once
#include "ussr/model.h"
#include "xml_util.h"

namespace ussr {

/// Read a USSR robot morphology file (root <MODULES>).
Model read_legacy_modules(const XmlSource& src, const pugi::xml_node& root);

/// Read a USSR simulation file (root <SIMULATION>) and the robot files it names.
Model read_legacy_simulation(const XmlSource& src, const pugi::xml_node& root);

}  // namespace ussr
