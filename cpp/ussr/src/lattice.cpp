// SPDX-License-Identifier: MIT
#include "ussr/lattice.h"

#include <cmath>
#include <stdexcept>

#include "ussr/error.h"
#include "ussr/module_types.h"

namespace ussr {

namespace {
struct Named { const char* name; double x, y, z, w; };
// USSR's quaternions (y-up world, ussr-facts 2.8), converted to z-up on use
const Named kNamed[] = {
    {"EW", 0.2705980500730985, 0.6532814824381882, 0.2705980500730985, 0.6532814824381882},
    {"WE", -0.2705980500730985, -0.6532814824381882, 0.2705980500730985, 0.6532814824381882},
    {"DU", -0.6532814824381882, 0.2705980500730985, 0.2705980500730985, 0.6532814824381882},
    {"UD", 0.2705980500730985, 0.6532814824381882, -0.6532814824381882, 0.2705980500730985},
    {"SN", 0.9238795325112867, 0.3826834323650898, 0.0, 0.0},
    {"NS", 0.0, 0.0, 0.9238795325112867, 0.3826834323650898},
    {"NS_BROKEN", 0.0, 0.0, 0.3826834323650898, -0.9238795325112867},
};
bool odd(int v) { return (v % 2) != 0; }
}  // namespace

Eigen::Quaterniond yup_to_zup() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
}

Eigen::Quaterniond atron_orientation(const std::string& name) {
  for (const auto& n : kNamed)
    if (name == n.name) return (yup_to_zup() * Eigen::Quaterniond(n.w, n.x, n.y, n.z)).normalized();
  throw std::invalid_argument(cat("unknown ATRON orientation '", name,
                                  "'; known: EW, WE, DU, UD, SN, NS, NS_BROKEN"));
}

std::vector<std::string> atron_orientation_names() {
  std::vector<std::string> out;
  for (const auto& n : kNamed) out.push_back(n.name);
  return out;
}

int atron_cell_axis(const std::array<int, 3>& c) {
  bool i = odd(c[0]), j = odd(c[1]), k = odd(c[2]);
  if (!i && !j && !k) return 0;
  if (i && j && !k) return 1;
  if (i && !j && k) return 2;
  return -1;
}

int atron_orientation_axis(const std::string& name) {
  Eigen::Vector3d z = atron_orientation(name) * Eigen::Vector3d::UnitZ();
  int axis = 0;
  z.cwiseAbs().maxCoeff(&axis);
  return axis;
}

std::string atron_cell_orientation(const std::array<int, 3>& c) {
  switch (atron_cell_axis(c)) {
    case 0: return "EW";
    case 1: return "NS";
    case 2: return "UD";
  }
  throw std::invalid_argument(cat("cell (", c[0], " ", c[1], " ", c[2],
                                  ") is not an ATRON lattice site: use all-even cells (x axis), "
                                  "odd-odd-even (y axis) or odd-even-odd (z axis)"));
}

Eigen::Vector3d atron_cell_position(const std::array<int, 3>& c) {
  return Eigen::Vector3d(c[0], c[1], c[2]) * kAtronUnit;
}

}  // namespace ussr
