// SPDX-License-Identifier: MIT
// Pairs of owners with points closer than a range, from a grid of cells of that size: linear in the
// number of points instead of quadratic (building and validating robots of thousands of modules).
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace ussr {

/// Every pair (a, b), a < b, of owners (owner[i] is the owner of points[i]) that have a point each
/// in the same or neighbouring cells of size `range`: a superset of the pairs with points within
/// `range`. Sorted, as a double loop over a < b would visit them; no duplicates.
inline std::vector<std::pair<int, int>> near_pairs(const std::vector<Eigen::Vector3d>& points,
                                                   const std::vector<int>& owner, double range) {
  using Cell = std::array<long, 3>;
  auto cell_of = [range](const Eigen::Vector3d& p) {
    return Cell{std::lround(std::floor(p.x() / range)), std::lround(std::floor(p.y() / range)),
                std::lround(std::floor(p.z() / range))};
  };
  std::map<Cell, std::vector<int>> grid;  // cell -> owners of its points
  for (size_t i = 0; i < points.size(); ++i) grid[cell_of(points[i])].push_back(owner[i]);
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < points.size(); ++i) {
    const Cell c = cell_of(points[i]);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(Cell{c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int b : it->second)
            if (b > owner[i]) pairs.emplace_back(owner[i], b);
        }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

}  // namespace ussr
