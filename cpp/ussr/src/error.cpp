// SPDX-License-Identifier: MIT
#include "ussr/error.h"

namespace ussr {

static std::string located(const std::string& file, int line, const std::string& what) {
  if (line > 0) return cat(file, ":", line, ": ", what);
  return cat(file, ": ", what);
}

DescriptionError::DescriptionError(const std::string& file, int line, const std::string& what)
    : Error(located(file, line, what)), file_(file), line_(line), reason_(what) {}

}  // namespace ussr
