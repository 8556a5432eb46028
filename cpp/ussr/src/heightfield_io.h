// SPDX-License-Identifier: MIT
// Internal: reading a grid of heights from a grayscale PNG, a .npy array, CSV text or inline text.
#pragma once
#include <string>
#include <vector>

namespace ussr {

/// A grid of values as read, row-major, row 0 first (an image's top row).
struct HeightGrid {
  int rows = 0, cols = 0;
  std::vector<double> values;
  double full_scale = 0;  ///< An image's white (255 or 65535); 0 for arrays, whose values are heights.
};

/// Read a .png (grayscale, 1 to 16 bits), .npy (2-D, numeric, little-endian) or .csv file, chosen by
/// its extension; the grid is bounded by kMaxHeightfieldSide and kMaxHeightfieldSamples before any
/// sample is stored. Throws std::invalid_argument with the reason (without the path).
HeightGrid read_height_file(const std::string& path);

/// Parse rows of numbers. csv: one row per line, numbers separated by commas, semicolons or
/// whitespace, blank lines and lines starting with '#' skipped, errors name the line; otherwise
/// (inline `heights`) rows separated by ';' or new lines, numbers by whitespace or commas, errors
/// name the row. Throws std::invalid_argument.
HeightGrid parse_height_rows(const std::string& text, bool csv);

}  // namespace ussr
