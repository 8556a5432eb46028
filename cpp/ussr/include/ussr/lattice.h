// SPDX-License-Identifier: MIT
// The ATRON surface-centred cubic lattice and its named orientations (z up).
#pragma once
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "ussr/model.h"

namespace ussr {

/// Rotation of a named ATRON orientation (EW, WE, DU, UD, SN, NS, NS_BROKEN) in our z-up frame.
/// Throws std::invalid_argument for an unknown name.
Eigen::Quaterniond atron_orientation(const std::string& name);

/// Names accepted by atron_orientation.
std::vector<std::string> atron_orientation_names();

/// The default orientation of a lattice cell (EW on x sites, UD on z sites, NS on y sites).
/// Throws std::invalid_argument if the cell is not an ATRON lattice site.
std::string atron_cell_orientation(const std::array<int, 3>& cell);

/// World axis (0 = x, 1 = y, 2 = z) of the rotation axis of a module at this cell, or -1 if not a site.
int atron_cell_axis(const std::array<int, 3>& cell);

/// World axis of a named orientation's rotation axis.
int atron_orientation_axis(const std::string& name);

/// Centre of the module at a lattice cell [m] (cell * unit).
Eigen::Vector3d atron_cell_position(const std::array<int, 3>& cell);

/// Rotation of a named M-TRAN orientation in our z-up frame. A name is two signed axes, e.g.
/// "+x+y": where the module's local x (from the male north block to the female south block) points,
/// then where joint 0's axis (local y) points. USSR's names ORI1 ... ORI3XY are accepted as aliases.
/// Throws std::invalid_argument for an unknown or degenerate name.
Eigen::Quaterniond mtran_orientation(const std::string& name);

/// The 24 names accepted by mtran_orientation, without the USSR aliases.
std::vector<std::string> mtran_orientation_names();

/// Our name of a USSR M-TRAN orientation alias (ORI1 ... ORI3XY), or the name itself.
std::string mtran_orientation_canonical(const std::string& name);

/// Centre (the link) of an M-TRAN module whose north block fills this cell and whose south block
/// fills the next cell along the orientation's first axis [m]; block centres sit at cell * kMtranCell.
Eigen::Vector3d mtran_cell_position(const std::array<int, 3>& cell, const std::string& orientation);

/// Conversion from USSR's y-up world to our z-up world (rotation of +90 degrees about x).
Eigen::Quaterniond yup_to_zup();

}  // namespace ussr
