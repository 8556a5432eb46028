// SPDX-License-Identifier: MIT
#include "ussr/lattice.h"

#include <cmath>
#include <stdexcept>

#include "ussr/error.h"
#include "ussr/module_types.h"

namespace ussr {

namespace {
struct Named {
  const char* name;
  double x, y, z, w;
};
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

Eigen::Quaterniond yup_to_zup() { return Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())); }

Eigen::Quaterniond atron_orientation(const std::string& name) {
  for (const auto& n : kNamed)
    if (name == n.name) return (yup_to_zup() * Eigen::Quaterniond(n.w, n.x, n.y, n.z)).normalized();
  throw std::invalid_argument(cat("unknown ATRON orientation '", name, "'; known: EW, WE, DU, UD, SN, NS, NS_BROKEN"));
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
    case 0:
      return "EW";
    case 1:
      return "NS";
    case 2:
      return "UD";
  }
  throw std::invalid_argument(cat("cell (", c[0], " ", c[1], " ", c[2],
                                  ") is not an ATRON lattice site: use all-even cells (x axis), "
                                  "odd-odd-even (y axis) or odd-even-odd (z axis)"));
}

Eigen::Vector3d atron_cell_position(const std::array<int, 3>& c) {
  return Eigen::Vector3d(c[0], c[1], c[2]) * kAtronUnit;
}

namespace {
// "+x" -> unit vector; false if malformed
bool signed_axis(const std::string& s, Eigen::Vector3d& out) {
  if (s.size() != 2 || (s[0] != '+' && s[0] != '-') || s[1] < 'x' || s[1] > 'z') return false;
  out = Eigen::Vector3d::Zero();
  out[s[1] - 'x'] = s[0] == '+' ? 1.0 : -1.0;
  return true;
}
// USSR's M-TRAN orientations (MTRANSimulation ORI*, Euler angles in the y-up world) in our names,
// found by composing jME's fromAngles (y, then z, then x) with the y-up to z-up turn
struct Alias {
  const char* ussr;
  const char* ours;
};
const Alias kMtranAliases[] = {{"ORI1", "+z+y"}, {"ORI1X", "+z+x"}, {"ORI1Y", "-z+y"}, {"ORI1XY", "-z-x"},
                               {"ORI2", "+x+y"}, {"ORI2X", "+x-z"}, {"ORI2Y", "-x-y"}, {"ORI2XY", "-x-z"},
                               {"ORI3", "+y-x"}, {"ORI3X", "+y-z"}, {"ORI3Y", "-y+x"}, {"ORI3XY", "-y-z"}};
}  // namespace

std::string mtran_orientation_canonical(const std::string& name) {
  for (const auto& a : kMtranAliases)
    if (name == a.ussr) return a.ours;
  return name;
}

Eigen::Quaterniond mtran_orientation(const std::string& name) {
  const std::string n = mtran_orientation_canonical(name);
  Eigen::Vector3d x, y;
  if (n.size() != 4 || !signed_axis(n.substr(0, 2), x) || !signed_axis(n.substr(2, 2), y) || x.dot(y) != 0)
    throw std::invalid_argument(cat("unknown M-TRAN orientation '", name,
                                    "'; a name is the direction of the module (north to south block) and then of "
                                    "joint 0's axis, two different axes, e.g. +x+y, -z+x (or USSR's ORI1 ... ORI3XY)"));
  Eigen::Matrix3d r;
  r.col(0) = x, r.col(1) = y, r.col(2) = x.cross(y);
  return Eigen::Quaterniond(r).normalized();
}

std::vector<std::string> mtran_orientation_names() {
  const char* axes[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  std::vector<std::string> out;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      if (a / 2 != b / 2) out.push_back(std::string(axes[a]) + axes[b]);
  return out;
}

Eigen::Vector3d mtran_cell_position(const std::array<int, 3>& c, const std::string& orientation) {
  Eigen::Vector3d along = mtran_orientation(orientation) * Eigen::Vector3d::UnitX();
  return (Eigen::Vector3d(c[0], c[1], c[2]) + 0.5 * along) * kMtranCell;
}

}  // namespace ussr
