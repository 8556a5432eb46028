// SPDX-License-Identifier: MIT
#include "ussr/model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "behaviour.h"
#include "near_pairs.h"
#include "module_spec.h"
#include "ussr/error.h"
#include "ussr/terrain.h"

namespace ussr {

int Model::find_module(const std::string& name) const {
  for (size_t i = 0; i < modules.size(); ++i)
    if (modules[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

constexpr double kMaxCoordinate = 10000;  // [m]

std::string file_of(const Model& model, const SourceRef& where) {
  if (!where.file.empty()) return where.file;
  return model.source.empty() ? "<model>" : model.source;
}

[[noreturn]] void fail(const Model& model, const SourceRef& where, const std::string& what) {
  throw DescriptionError(file_of(model, where), where.line, what);
}

// connector position in the world from the description alone (joints at their initial angles)
Eigen::Vector3d connector_at(const ModuleDef& def, const ModuleSpec& spec, int c) {
  const ConnectorSpec& cs = spec.connectors[c];
  const Pose part = initial_part_frames(spec, def)[cs.part];
  return def.pose.pos + def.pose.rot * (part.pos + part.rot * cs.pos);
}

// world positions of a module's overlap points (block centres)
std::vector<Eigen::Vector3d> overlap_points(const ModuleDef& def, const ModuleSpec& spec) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : spec.overlap_points) out.push_back(def.pose.pos + def.pose.rot * p);
  return out;
}

// every numeric world and comm field within its range (ussr/parameter_fields.h), then what the table
// cannot say
void check_world(const Model& model) {
  const WorldConfig& w = model.params.world;
  SourceRef top{model.source, 0};
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) fail(model, top, what);
  };
  try {
    check_fields(w);
    check_fields(model.params.comm);
  } catch (const std::invalid_argument& e) {
    fail(model, top, e.what());
  }
  need(w.ground.friction >= 0 && std::isfinite(w.ground.friction),
       cat("ground friction must be non-negative, got ", w.ground.friction));
  need(model.duration > 0 && std::isfinite(model.duration), cat("run duration must be positive, got ", model.duration));
}

}  // namespace

void validate(const Model& model) {
  check_world(model);
  validate_terrain(model);
  if (model.modules.empty()) fail(model, SourceRef{model.source, 0}, "the model has no modules");
  // one spec per module type (a large robot has thousands of modules of a few types)
  std::map<std::pair<std::string, bool>, ModuleSpec> by_type;
  std::vector<const ModuleSpec*> specs;
  std::set<std::string> names;
  for (const ModuleDef& m : model.modules) {
    if (m.name.empty()) fail(model, m.where, "a module has an empty name");
    if (!names.insert(m.name).second) fail(model, m.where, cat("duplicate module name '", m.name, "'"));
    try {
      auto type = by_type.find(std::pair{m.type, m.legacy_type});
      if (type == by_type.end())
        type = by_type
                   .emplace(std::pair{m.type, m.legacy_type},
                            build_module_spec(parse_module_type(m.type, m.legacy_type, model.params)))
                   .first;
      specs.push_back(&type->second);
      parse_behaviour(m.behaviour);
    } catch (const std::invalid_argument& e) {
      fail(model, m.where, cat("module '", m.name, "': ", e.what()));
    }
    const ModuleSpec& spec = *specs.back();
    if (!m.pin.empty() && part_index(spec, m.pin) < 0) {
      std::string parts;
      for (const auto& p : spec.parts)
        parts += (parts.empty() ? "" : (&p == &spec.parts.back() ? " or " : ", ")) + p.name;
      fail(model, m.where, cat("module '", m.name, "': pin must be ", parts, ", got '", m.pin, "'"));
    }
    if (!m.pose.pos.allFinite() || !m.pose.rot.coeffs().allFinite())
      fail(model, m.where, cat("module '", m.name, "': pose is not finite"));
    // ODE works in doubles, but contacts and joints lose their precision far from the origin
    if (m.pose.pos.cwiseAbs().maxCoeff() > kMaxCoordinate)
      fail(model, m.where,
           cat("module '", m.name, "': position (", m.pose.pos.x(), ", ", m.pose.pos.y(), ", ", m.pose.pos.z(),
               ") m is more than ", kMaxCoordinate, " m from the origin"));
    if (!std::isfinite(m.joint_angle) || !std::isfinite(m.joint_angle_1))
      fail(model, m.where, cat("module '", m.name, "': joint angle is not finite"));
    if (spec.joints.size() < 2 && m.joint_angle_1 != 0)
      fail(model, m.where,
           cat("module '", m.name, "': a ", m.type, " module has one joint, but a second joint angle is given"));
    // joints whose range is fixed (M-TRAN) must start inside it
    for (size_t j = 0; j < spec.joints.size(); ++j) {
      const JointSpec& js = spec.joints[j];
      double a = initial_joint_angle(m, static_cast<int>(j));
      if (js.limited && !js.about_home && (a < js.lo - 1e-9 || a > js.hi + 1e-9))
        fail(model, m.where,
             cat("module '", m.name, "': joint ", j, " starts at ", a * 180 / M_PI, " degrees, outside its range [",
                 js.lo * 180 / M_PI, ", ", js.hi * 180 / M_PI, "]"));
    }
    const size_t nc = spec.connectors.size();
    if (m.ir_loss.size() > 1 && m.ir_loss.size() != nc)
      fail(model, m.where, cat("module '", m.name, "': ir_loss needs 1 or ", nc, " values, got ", m.ir_loss.size()));
    for (double p : m.ir_loss)
      if (!(p >= 0 && p <= 1)) fail(model, m.where, cat("module '", m.name, "': ir_loss must be in [0, 1], got ", p));
    if (m.controller.empty() && !m.controller_args.empty())
      fail(model, m.where, cat("module '", m.name, "': controller arguments without a controller"));
  }
  // modules whose centres (M-TRAN: block centres) are closer than the types allow overlap; the
  // first such pair in the order of a double loop over a < b is reported
  std::vector<Eigen::Vector3d> points;
  std::vector<int> owner;
  double reach = 0;
  for (size_t a = 0; a < model.modules.size(); ++a) {
    for (const auto& p : overlap_points(model.modules[a], *specs[a]))
      points.push_back(p), owner.push_back(static_cast<int>(a));
    reach = std::max(reach, specs[a]->min_centre_distance);
  }
  if (reach > 0)
    for (auto [a, b] : near_pairs(points, owner, reach)) {
      double d = 1e300;
      for (const auto& pa : overlap_points(model.modules[a], *specs[a]))
        for (const auto& pb : overlap_points(model.modules[b], *specs[b])) d = std::min(d, (pa - pb).norm());
      // two modules of a type may come as close as the type's lattice allows; of two types, halfway
      double min_d = 0.5 * (specs[a]->min_centre_distance + specs[b]->min_centre_distance);
      if (d < min_d)
        fail(model, model.modules[b].where,
             cat("module '", model.modules[b].name, "' overlaps module '", model.modules[a].name, "'",
                 model.modules[a].where.line ? cat(" (line ", model.modules[a].where.line, ")") : std::string(),
                 ": centres ", d, " m apart, at least ", min_d, " m needed"));
    }
  // explicit connections: valid connectors, male to female, free, and touching
  std::set<std::pair<int, int>> used;
  for (const ConnectionDef& c : model.connections) {
    const int nm = static_cast<int>(model.modules.size());
    if (c.a < 0 || c.a >= nm || c.b < 0 || c.b >= nm) fail(model, c.where, "connection names an unknown module");
    if (c.a == c.b) fail(model, c.where, "a module cannot connect to itself");
    const int na = static_cast<int>(specs[c.a]->connectors.size()),
              nb = static_cast<int>(specs[c.b]->connectors.size());
    if (c.ca < 0 || c.ca >= na) fail(model, c.where, cat("connector ", c.ca, " out of range [0, ", na, ")"));
    if (c.cb < 0 || c.cb >= nb) fail(model, c.where, cat("connector ", c.cb, " out of range [0, ", nb, ")"));
    if (specs[c.a]->connectors[c.ca].male == specs[c.b]->connectors[c.cb].male)
      fail(model, c.where,
           cat("connection ", model.modules[c.a].name, ":", c.ca, " - ", model.modules[c.b].name, ":", c.cb,
               " joins two ", specs[c.a]->connectors[c.ca].male ? "male" : "female",
               " connectors; only male-female pairs latch"));
    if (!used.insert({c.a, c.ca}).second || !used.insert({c.b, c.cb}).second)
      fail(model, c.where, "a connector appears in two connections");
    double d =
        (connector_at(model.modules[c.a], *specs[c.a], c.ca) - connector_at(model.modules[c.b], *specs[c.b], c.cb))
            .norm();
    if (d > 0.01)
      fail(model, c.where,
           cat("connectors ", model.modules[c.a].name, ":", c.ca, " and ", model.modules[c.b].name, ":", c.cb, " are ",
               d, " m apart; they must touch (< 0.01 m) to connect"));
  }
}

}  // namespace ussr
