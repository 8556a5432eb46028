// SPDX-License-Identifier: MIT
// Robot and simulation descriptions: the ussr XML format and legacy USSR files.
#pragma once
#include <string>

#include "ussr/model.h"

namespace ussr {

/// Load a description file: ussr XML (<ussr>), or a legacy USSR robot (<MODULES>) or simulation
/// (<SIMULATION>) file, converted from y-up. Throws DescriptionError with file and line.
Model load_description(const std::string& path);

/// Parse description text; name appears in errors, base_dir resolves relative file references.
Model parse_description(const std::string& text, const std::string& name = "<string>",
                        const std::string& base_dir = ".");

}  // namespace ussr
