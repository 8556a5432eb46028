// SPDX-License-Identifier: MIT
// ussr._core: thin pybind11 bindings; names equal the C++ names.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "ussr/comm.h"
#include "ussr/config.h"
#include "ussr/description.h"
#include "ussr/diagnostics.h"
#include "ussr/error.h"
#include "ussr/lattice.h"
#include "ussr/model.h"
#include "ussr/host.h"
#include "ussr/module_types.h"
#include "ussr/parameters.h"
#include "ussr/terrain.h"
#include "ussr/world.h"

namespace py = pybind11;
using namespace ussr;

void bind_protocol(py::module_& parent);  // protocol.cpp: ussr._core.protocol, the wire codec

namespace {

// long stepping calls give the interpreter a chance to run its signal handlers every this many steps
constexpr int kStepsBetweenSignals = 2000;

void check_signals() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

py::array_t<double> quat_to_array(const Eigen::Quaterniond& q) {
  py::array_t<double> a(4);
  auto r = a.mutable_unchecked<1>();
  r(0) = q.w(), r(1) = q.x(), r(2) = q.y(), r(3) = q.z();
  return a;
}

Eigen::Quaterniond array_to_quat(const Eigen::Vector4d& v) {
  Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
  USSR_THROW_UNLESS(std::abs(q.norm() - 1.0) < 1e-6, "rotation must be a unit quaternion (w, x, y, z), norm ",
                    q.norm());
  return q;
}

// a read-only numpy view of core-owned memory; the World (nurse) keeps the buffer (patient) alive
py::array view(const py::object& owner, const double* data, py::ssize_t rows, py::ssize_t cols) {
  std::vector<py::ssize_t> shape = cols > 0 ? std::vector<py::ssize_t>{rows, cols} : std::vector<py::ssize_t>{rows};
  py::array a(py::dtype::of<double>(), shape, {}, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "ussr core: ODE world, module models, descriptions (private; use the ussr package).";
  m.attr("__version__") = USSR_VERSION;
  m.attr("build_id") = USSR_BUILD_ID;  // git describe of the source it was built from
  bind_protocol(m);

  // exceptions: ussr.Error and its subclasses
  static py::handle error = py::exception<Error>(m, "Error").release();
  static py::handle description_error = py::exception<DescriptionError>(m, "DescriptionError", error).release();
  static py::handle physics_error = py::exception<PhysicsError>(m, "PhysicsError", error).release();
  static py::handle controller_error = py::exception<ControllerError>(m, "ControllerError", error).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const DescriptionError& e) {
      py::object exc = py::reinterpret_borrow<py::object>(description_error)(e.what());
      exc.attr("file") = e.file();
      exc.attr("line") = e.line();
      exc.attr("reason") = e.reason();
      PyErr_SetObject(description_error.ptr(), exc.ptr());
    } catch (const PhysicsError& e) {
      PyErr_SetString(physics_error.ptr(), e.what());
    } catch (const ControllerError& e) {
      PyErr_SetString(controller_error.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  py::enum_<RigidMode>(m, "RigidMode").value("merge", RigidMode::merge).value("fixed_joint", RigidMode::fixed_joint);
  py::enum_<CollisionShape>(m, "CollisionShape")
      .value("convex", CollisionShape::convex)
      .value("mesh", CollisionShape::mesh);
  py::enum_<Direction>(m, "Direction")
      .value("shortest", Direction::shortest)
      .value("positive", Direction::positive)
      .value("negative", Direction::negative);
  py::enum_<JointMode>(m, "JointMode")
      .value("hold", JointMode::hold)
      .value("position", JointMode::position)
      .value("velocity", JointMode::velocity)
      .value("off", JointMode::off);
  py::enum_<ModuleKind>(m, "ModuleKind").value("atron", ModuleKind::atron).value("mtran", ModuleKind::mtran);
  py::enum_<ConnectorState>(m, "ConnectorState")
      .value("idle", ConnectorState::idle)
      .value("connecting", ConnectorState::connecting)
      .value("connected", ConnectorState::connected)
      .value("disconnecting", ConnectorState::disconnecting);

  py::class_<Material>(m, "Material")
      .def(py::init<>())
      .def_readwrite("name", &Material::name)
      .def_readwrite("friction", &Material::friction)
      .def_readwrite("bounce", &Material::bounce);
  m.def("material_by_name", py::overload_cast<const std::string&>(&material_by_name), py::arg("name"));
  m.def("material_names", &material_names);

  // configs start from the calibrated defaults (calibration/parameters/world.toml); their numeric
  // fields are the rows of ussr/parameter_fields.h
#define USSR_BIND_FIELD(type, name, lo, hi, unit, doc) .def_readwrite(#name, &S::name, doc " [" unit "]")
  {
    using S = WorldConfig;
    py::class_<S>(m, "WorldConfig")
        .def(py::init([] { return default_world_config(); }))
        .def(py::init<const S&>(), py::arg("other"), "A copy.") USSR_WORLD_FIELDS(USSR_BIND_FIELD)
        .def_readwrite("ground", &S::ground)
        .def_readwrite("rigid", &S::rigid)
        .def_readwrite("shape", &S::shape);
  }
  {
    using S = CommConfig;
    py::class_<S>(m, "CommConfig")
        .def(py::init([] { return default_comm_config(); }))
        .def(py::init<const S&>(), py::arg("other"), "A copy.") USSR_COMM_FIELDS(USSR_BIND_FIELD);
  }
#undef USSR_BIND_FIELD

  py::class_<FieldInfo>(m, "FieldInfo", "One numeric parameter field (cpp/ussr/include/ussr/parameter_fields.h).")
      .def_readonly("key", &FieldInfo::key)
      .def_readonly("type", &FieldInfo::type)
      .def_readonly("lo", &FieldInfo::lo)
      .def_readonly("hi", &FieldInfo::hi)
      .def_readonly("unit", &FieldInfo::unit)
      .def_readonly("doc", &FieldInfo::doc)
      .def("__repr__", [](const FieldInfo& f) {
        return cat("FieldInfo('", f.key, "', ", f.type, ", [", f.lo, ", ", f.hi, "] ", f.unit, ")");
      });
  m.def("parameter_fields", &parameter_fields,
        "Every numeric field of the world, comm, atron and mtran sections: key, type, range, unit, doc.");

  // the calibrated parameters, addressed by key ("atron.max_torque", ...)
  py::class_<Parameters>(m, "Parameters")
      .def(py::init([] { return default_parameters(); }))
      .def_readwrite("world", &Parameters::world)
      .def_readwrite("comm", &Parameters::comm)
      .def_readonly("materials", &Parameters::materials)
      .def_readonly("sources", &Parameters::sources)
      // an unknown key is a KeyError, as for a dict (pybind11 would make std::out_of_range an IndexError)
      .def(
          "get",
          [](const Parameters& p, const std::string& key) {
            try {
              return p.get(key);
            } catch (const std::out_of_range& e) {
              throw py::key_error(e.what());
            }
          },
          py::arg("key"))
      .def(
          "set",
          [](Parameters& p, const std::string& key, double value) {
            try {
              p.set(key, value);
            } catch (const std::out_of_range& e) {
              throw py::key_error(e.what());
            }
          },
          py::arg("key"), py::arg("value"))
      .def("keys", &Parameters::keys)
      .def("__repr__", [](const Parameters& p) { return cat("Parameters(", p.sources.size(), " sources)"); });
  m.def("default_parameters", [] { return default_parameters(); });
  m.def("embedded_parameter_files", &embedded_parameter_files);
  m.def("parse_parameters", &parse_parameters, py::arg("text"), py::arg("name") = "<string>",
        py::arg("base") = default_parameters());
  m.def("load_parameters", &load_parameters, py::arg("path"), py::arg("base") = default_parameters());

  py::class_<Pose>(m, "Pose")
      .def(py::init<>())
      .def(py::init(
               [](const Eigen::Vector3d& pos, const Eigen::Vector4d& rot) { return Pose{pos, array_to_quat(rot)}; }),
           py::arg("pos"), py::arg("rot"))
      .def_readwrite("pos", &Pose::pos)
      .def_property(
          "rot", [](const Pose& p) { return quat_to_array(p.rot); },
          [](Pose& p, const Eigen::Vector4d& v) { p.rot = array_to_quat(v); })
      .def("__repr__", [](const Pose& p) {
        return cat("Pose(pos=[", p.pos.x(), ", ", p.pos.y(), ", ", p.pos.z(), "], rot=[", p.rot.w(), ", ", p.rot.x(),
                   ", ", p.rot.y(), ", ", p.rot.z(), "])");
      });

  py::class_<SourceRef>(m, "SourceRef").def_readonly("file", &SourceRef::file).def_readonly("line", &SourceRef::line);

  py::class_<ModuleDef>(m, "ModuleDef")
      .def(py::init<>())
      .def_readwrite("name", &ModuleDef::name)
      .def_readwrite("type", &ModuleDef::type)
      .def_readwrite("legacy_type", &ModuleDef::legacy_type)
      .def_readwrite("robot", &ModuleDef::robot)
      .def_readwrite("pose", &ModuleDef::pose)
      .def_readwrite("joint_angle", &ModuleDef::joint_angle)
      .def_readwrite("joint_angle_1", &ModuleDef::joint_angle_1)
      .def_readwrite("labels", &ModuleDef::labels)
      .def_readwrite("behaviour", &ModuleDef::behaviour)
      .def_readwrite("pin", &ModuleDef::pin)
      .def_readwrite("controller", &ModuleDef::controller)
      .def_readwrite("controller_args", &ModuleDef::controller_args)
      .def_readwrite("ir_loss", &ModuleDef::ir_loss)
      .def_readonly("where", &ModuleDef::where);

  py::class_<ConnectionDef>(m, "ConnectionDef")
      .def(py::init([](int a, int ca, int b, int cb) { return ConnectionDef{a, ca, b, cb, {}}; }), py::arg("a"),
           py::arg("ca"), py::arg("b"), py::arg("cb"))
      .def_readwrite("a", &ConnectionDef::a)
      .def_readwrite("ca", &ConnectionDef::ca)
      .def_readwrite("b", &ConnectionDef::b)
      .def_readwrite("cb", &ConnectionDef::cb);

  py::enum_<TerrainShape>(m, "TerrainShape")
      .value("box", TerrainShape::box)
      .value("wedge", TerrainShape::wedge)
      .value("heightfield", TerrainShape::heightfield);
  // a piece made in Python starts as a 1 m box of the default ground material
  py::class_<TerrainPiece>(m, "TerrainPiece")
      .def(py::init([] {
        TerrainPiece t;
        t.material = default_parameters().world.ground;
        return t;
      }))
      .def_readwrite("shape", &TerrainPiece::shape)
      .def_readwrite("element", &TerrainPiece::element)
      .def_readwrite("name", &TerrainPiece::name)
      .def_readwrite("pose", &TerrainPiece::pose)
      .def_readwrite("size", &TerrainPiece::size)
      .def_readwrite("rows", &TerrainPiece::rows)
      .def_readwrite("cols", &TerrainPiece::cols)
      // a copy as a numpy array (a large field as a list of floats would be slow to make)
      .def_property(
          "heights", [](const TerrainPiece& t) { return py::array_t<double>(t.heights.size(), t.heights.data()); },
          [](TerrainPiece& t, const std::vector<double>& h) { t.heights = h; })
      .def_readwrite("material", &TerrainPiece::material)
      .def_readonly("where", &TerrainPiece::where)
      .def("__repr__", [](const TerrainPiece& t) {
        return cat("TerrainPiece(", t.element.empty() ? "terrain" : t.element,
                   t.name.empty() ? "" : " '" + t.name + "'", ", size=[", t.size.x(), ", ", t.size.y(), ", ",
                   t.size.z(), "])");
      });
  m.def("terrain_height", py::overload_cast<const std::vector<TerrainPiece>&, double, double>(&terrain_height),
        py::arg("terrain"), py::arg("x"), py::arg("y"),
        "Height of the highest terrain top above (x, y) [m], or -inf where there is none.");
  m.attr("MAX_HEIGHTFIELD_SIDE") = kMaxHeightfieldSide;
  m.attr("MAX_HEIGHTFIELD_SAMPLES") = kMaxHeightfieldSamples;
  m.attr("MAX_TERRAIN_SAMPLES") = kMaxTerrainSamples;
  m.attr("MAX_TERRAIN_PIECES") = kMaxTerrainPieces;

  py::class_<Model>(m, "Model")
      .def(py::init<>())
      .def_readwrite("params", &Model::params)
      // the same objects as params.world and params.comm (one copy of each setting)
      .def_property(
          "world", [](Model& mo) -> WorldConfig& { return mo.params.world; },
          [](Model& mo, const WorldConfig& w) { mo.params.world = w; }, py::return_value_policy::reference_internal)
      .def_property(
          "comm", [](Model& mo) -> CommConfig& { return mo.params.comm; },
          [](Model& mo, const CommConfig& c) { mo.params.comm = c; }, py::return_value_policy::reference_internal)
      .def_readwrite("modules", &Model::modules)
      .def_readwrite("connections", &Model::connections)
      .def_readwrite("terrain", &Model::terrain)
      .def_readwrite("infer_connections", &Model::infer_connections)
      .def_readwrite("duration", &Model::duration)
      .def_readwrite("seed", &Model::seed)
      .def_readwrite("source", &Model::source)
      .def("find_module", &Model::find_module, py::arg("name"));
  m.def("validate", &validate, py::arg("model"));
  m.def("load_description", &load_description, py::arg("path"));
  m.def("apply_world_preset", &apply_world_preset, py::arg("world"), py::arg("name"), py::arg("params"),
        "Set the fields of a named world preset (e.g. 'ussr-ase') on a WorldConfig; ValueError for an unknown one.");
  m.def("parse_description", &parse_description, py::arg("text"), py::arg("name") = "<string>",
        py::arg("base_dir") = ".");

  m.def("known_module_types", &known_module_types);
  m.def("atron_orientation", [](const std::string& n) { return quat_to_array(atron_orientation(n)); }, py::arg("name"));
  m.def("atron_orientation_names", &atron_orientation_names);
  m.def("atron_cell_orientation", &atron_cell_orientation, py::arg("cell"));
  m.def("atron_cell_position", &atron_cell_position, py::arg("cell"));
  m.attr("ATRON_UNIT") = kAtronUnit;
  m.def("mtran_orientation", [](const std::string& n) { return quat_to_array(mtran_orientation(n)); }, py::arg("name"));
  m.def("mtran_orientation_names", &mtran_orientation_names);
  m.def("mtran_cell_position", &mtran_cell_position, py::arg("cell"), py::arg("orientation") = "+x+y");
  m.attr("MTRAN_CELL") = kMtranCell;
  m.attr("DIRECT_ALWAYS") = kDirectAlways;

  py::class_<WorldStats>(m, "WorldStats")
      .def_readonly("steps", &WorldStats::steps)
      .def_readonly("bodies", &WorldStats::bodies)
      .def_readonly("joints", &WorldStats::joints)
      .def_readonly("contacts", &WorldStats::contacts)
      .def_readonly("contacts_total", &WorldStats::contacts_total)
      .def_readonly("ode_messages", &WorldStats::ode_messages)
      .def_readonly("connects", &WorldStats::connects)
      .def_readonly("disconnects", &WorldStats::disconnects)
      .def_readonly("connect_failures", &WorldStats::connect_failures)
      .def_readonly("reclusters", &WorldStats::reclusters)
      .def_readonly("brake_steps", &WorldStats::brake_steps)
      .def_readonly("islands_direct", &WorldStats::islands_direct)
      .def_readonly("islands_iterative", &WorldStats::islands_iterative)
      .def_readonly("max_island_rows", &WorldStats::max_island_rows);

  py::class_<HostTimings>(m, "HostTimings", "Wall time the controller host spent outside World.step [s].")
      .def_readonly("controllers", &HostTimings::controllers)
      .def_readonly("comm", &HostTimings::comm)
      .def_readonly("turns", &HostTimings::turns);

  py::class_<StepTimings>(m, "StepTimings", "Wall time spent in World.step since reset [s], by stage.")
      .def_readonly("total", &StepTimings::total)
      .def_readonly("collision", &StepTimings::collision)
      .def_readonly("solver", &StepTimings::solver)
      .def_readonly("recording", &StepTimings::recording);

  py::class_<Connection>(m, "Connection")
      .def_readonly("module_a", &Connection::module_a)
      .def_readonly("connector_a", &Connection::connector_a)
      .def_readonly("module_b", &Connection::module_b)
      .def_readonly("connector_b", &Connection::connector_b)
      .def("__repr__", [](const Connection& c) {
        return cat("Connection(", c.module_a, ":", c.connector_a, " - ", c.module_b, ":", c.connector_b, ")");
      });

  py::class_<PartShape>(m, "PartShape")
      .def_readonly("name", &PartShape::name)
      .def_readonly("points", &PartShape::points)
      .def_readonly("faces", &PartShape::faces);
  py::class_<ConnectorGeometry>(m, "ConnectorGeometry")
      .def_readonly("part", &ConnectorGeometry::part)
      .def_readonly("pos", &ConnectorGeometry::pos)
      .def_readonly("normal", &ConnectorGeometry::normal)
      .def_readonly("male", &ConnectorGeometry::male);

  py::class_<World>(m, "World")
      .def(py::init<const Model&, std::uint64_t>(), py::arg("model"), py::arg("seed") = 0)
      .def_property_readonly("model", &World::model)
      .def("reset", &World::reset, py::arg("seed"))
      .def(
          "step",
          [](World& w, int n) {
            USSR_THROW_UNLESS(n >= 0, "step count must be non-negative, got ", n);
            for (int done = 0; done < n; done += kStepsBetweenSignals) {
              {
                py::gil_scoped_release release;
                w.step(std::min(kStepsBetweenSignals, n - done));
              }
              check_signals();
            }
          },
          py::arg("n") = 1)
      .def_property_readonly("time", &World::time)
      .def_property_readonly("dt", &World::dt)
      .def_property_readonly("seed", &World::seed)
      .def_property_readonly("usable", &World::usable)
      .def("stats", &World::stats)
      .def("timings", &World::timings)
      .def("num_modules", &World::num_modules)
      .def("module_index", &World::module_index, py::arg("name"))
      .def("module_name", &World::module_name, py::arg("m"))
      .def("module_kind", &World::module_kind, py::arg("m"))
      .def("num_parts", &World::num_parts, py::arg("m"))
      .def("module_pose", &World::module_pose, py::arg("m"))
      .def("part_pose", &World::part_pose, py::arg("m"), py::arg("p"))
      .def("module_velocity", &World::module_velocity, py::arg("m"))
      .def("center_of_mass", py::overload_cast<>(&World::center_of_mass, py::const_))
      .def("center_of_mass", py::overload_cast<const std::vector<int>&>(&World::center_of_mass, py::const_),
           py::arg("modules"))
      .def("total_mass", &World::total_mass)
      .def("num_joints", &World::num_joints, py::arg("m"))
      .def("joint_angle", &World::joint_angle, py::arg("m"), py::arg("j") = 0)
      .def("joint_speed", &World::joint_speed, py::arg("m"), py::arg("j") = 0)
      .def("joint_mode", &World::joint_mode, py::arg("m"), py::arg("j") = 0)
      .def("joint_range", &World::joint_range, py::arg("m"), py::arg("j") = 0,
           "(lo, hi) [rad] of a limited joint (hi - lo < 2 pi, may reach past pi), None for an unlimited one.")
      .def("is_rotating", &World::is_rotating, py::arg("m"), py::arg("j") = 0)
      .def("rotate_to", &World::rotate_to, py::arg("m"), py::arg("angle"), py::arg("dir") = Direction::shortest,
           py::arg("j") = 0)
      .def("rotate_continuous", &World::rotate_continuous, py::arg("m"), py::arg("speed"), py::arg("j") = 0)
      .def("stop", &World::stop, py::arg("m"), py::arg("j") = 0)
      .def("power_off", &World::power_off, py::arg("m"))
      .def("tilt", &World::tilt, py::arg("m"))
      .def("push", &World::push, py::arg("m"), py::arg("force"), py::arg("duration"))
      .def("pushes_pending", &World::pushes_pending)
      .def("num_connectors", &World::num_connectors, py::arg("m"))
      .def("is_male", &World::is_male, py::arg("m"), py::arg("c"))
      .def("connector_state", &World::connector_state, py::arg("m"), py::arg("c"))
      .def("is_connected", &World::is_connected, py::arg("m"), py::arg("c"))
      .def("is_other_connector_nearby", &World::is_other_connector_nearby, py::arg("m"), py::arg("c"))
      .def("connect", &World::connect, py::arg("m"), py::arg("c"))
      .def("disconnect", &World::disconnect, py::arg("m"), py::arg("c"))
      .def("connections", &World::connections)
      .def("connector_position", &World::connector_position, py::arg("m"), py::arg("c"))
      .def("connector_normal", &World::connector_normal, py::arg("m"), py::arg("c"))
      .def("keep_frames", &World::keep_frames, py::arg("interval"))
      .def(
          "take_frames",
          [](World& w) {
            Frames f = w.take_frames();
            const py::ssize_t n = static_cast<py::ssize_t>(f.time.size()), parts = w.num_parts_total();
            auto array = [n](const std::vector<float>& v, std::vector<py::ssize_t> shape) {
              shape.insert(shape.begin(), n);
              py::array_t<float> a(shape);
              std::copy(v.begin(), v.end(), a.mutable_data());
              return a;
            };
            py::list changes;
            for (const ConnectionChange& c : f.connection_changes)
              changes.append(py::make_tuple(c.time, c.connected, c.connection.module_a, c.connection.connector_a,
                                            c.connection.module_b, c.connection.connector_b));
            py::dict d;
            d["time"] = py::array_t<double>(n, f.time.data());
            d["part_pos"] = array(f.part_pos, {parts, 3});
            d["part_quat"] = array(f.part_quat, {parts, 4});
            d["joint_angle"] = array(f.joint_angle, {static_cast<py::ssize_t>(w.num_joints_total())});
            d["connection_changes"] = changes;
            return d;
          },
          "The frames kept since the last call as numpy arrays (time, part_pos, part_quat, joint_angle) and "
          "connection_changes, a list of (time, connected, module_a, connector_a, module_b, connector_b).")
      .def("part_shape", &World::part_shape, py::arg("m"), py::arg("p"))
      .def("connector_geometry", &World::connector_geometry, py::arg("m"), py::arg("c"))
      .def("proximity", &World::proximity, py::arg("m"), py::arg("c"), py::arg("range") = 0.3)
      .def("set_behaviour", &World::set_behaviour, py::arg("m"), py::arg("spec"))
      .def("state_hash", &World::state_hash)
      .def("num_parts_total", &World::num_parts_total)
      .def("num_joints_total", &World::num_joints_total)
      .def_property_readonly("part_positions",
                             [](py::object self) {
                               World& w = self.cast<World&>();
                               return view(self, w.part_positions(), w.num_parts_total(), 3);
                             })
      .def_property_readonly("part_quaternions",
                             [](py::object self) {
                               World& w = self.cast<World&>();
                               return view(self, w.part_quaternions(), w.num_parts_total(), 4);
                             })
      .def_property_readonly("module_positions",
                             [](py::object self) {
                               World& w = self.cast<World&>();
                               return view(self, w.module_positions(), w.num_modules(), 3);
                             })
      .def_property_readonly("joint_angles", [](py::object self) {
        World& w = self.cast<World&>();
        return view(self, w.joint_angles(), w.num_joints_total(), 0);
      });

  py::class_<Packet>(m, "Packet")
      .def_readonly("channel", &Packet::channel)
      .def_readonly("sender", &Packet::from)
      .def_readonly("time", &Packet::time)
      .def_property_readonly("data", [](const Packet& p) {
        return py::bytes(reinterpret_cast<const char*>(p.data.data()), p.data.size());
      });
  py::class_<CommCounters>(m, "CommCounters")
      .def_readonly("sent", &CommCounters::sent)
      .def_readonly("received", &CommCounters::received)
      .def_readonly("dropped", &CommCounters::dropped)
      .def("__repr__", [](const CommCounters& c) {
        return cat("CommCounters(sent=", c.sent, ", received=", c.received, ", dropped=", c.dropped, ")");
      });
  m.attr("RADIO_CHANNEL") = kRadioChannel;
  auto to_bytes = [](const py::bytes& b) {
    std::string s = b;
    return std::vector<std::uint8_t>(s.begin(), s.end());
  };
  // the Comm belongs to its World (nurse keeps patient alive)
  py::class_<Comm>(m, "Comm")
      .def(py::init<const World&, std::uint64_t>(), py::arg("world"), py::arg("seed") = 0, py::keep_alive<1, 2>())
      .def(
          "send", [to_bytes](Comm& c, int mod, int ch, const py::bytes& d) { return c.send(mod, ch, to_bytes(d)); },
          py::arg("m"), py::arg("channel"), py::arg("data"))
      .def(
          "broadcast", [to_bytes](Comm& c, const py::bytes& d) { c.broadcast(to_bytes(d)); }, py::arg("data"))
      .def(
          "send_to", [to_bytes](Comm& c, int mod, const py::bytes& d) { c.send_to(mod, to_bytes(d)); }, py::arg("m"),
          py::arg("data"))
      .def("advance", &Comm::advance)
      .def("next_delivery", &Comm::next_delivery)
      .def("has_packets", &Comm::has_packets, py::arg("m"))
      .def("take", &Comm::take, py::arg("m"))
      .def("counters", &Comm::counters, py::arg("m"));

  py::class_<HostConfig>(m, "HostConfig")
      .def(py::init<>())
      .def_readwrite("endpoint", &HostConfig::endpoint)
      .def_readwrite("turn_timeout", &HostConfig::turn_timeout)
      .def_readwrite("blocked_timeout", &HostConfig::blocked_timeout)
      .def_readwrite("strict", &HostConfig::strict)
      .def_readwrite("proximity_range", &HostConfig::proximity_range);
  py::enum_<HostEventKind>(m, "HostEventKind")
      .value("log", HostEventKind::log)
      .value("connected", HostEventKind::connected)
      .value("exited", HostEventKind::exited)
      .value("hung", HostEventKind::hung)
      .value("protocol", HostEventKind::protocol)
      .value("refused", HostEventKind::refused);
  py::class_<HostEvent>(m, "HostEvent")
      .def_readonly("time", &HostEvent::time)
      .def_readonly("module", &HostEvent::module)
      .def_readonly("kind", &HostEvent::kind)
      .def_readonly("text", &HostEvent::text)
      .def_property_readonly("fault", &HostEvent::fault)
      .def("__repr__",
           [](const HostEvent& e) { return cat("HostEvent(t=", e.time, ", module=", e.module, ", ", e.text, ")"); });
  py::class_<ControllerHost>(m, "ControllerHost")
      .def(py::init<World&, const HostConfig&, std::uint64_t>(), py::arg("world"), py::arg("config"), py::arg("seed"),
           py::keep_alive<1, 2>())
      .def_property_readonly("endpoint", &ControllerHost::endpoint)
      .def("launch", &ControllerHost::launch, py::arg("m"), py::arg("argv"), py::arg("args") = "")
      .def("expect", &ControllerHost::expect, py::arg("m"), py::arg("args") = "", py::arg("token") = "")
      .def("wait_hellos", &ControllerHost::wait_hellos, py::arg("timeout"), py::call_guard<py::gil_scoped_release>())
      .def("missing", &ControllerHost::missing)
      .def(
          "run_until",
          [](ControllerHost& h, double t) {
            // in slices of kStepsBetweenSignals steps, so Ctrl-C and SIGTERM are seen within a slice; the
            // run is the same (a slice boundary is a control point at which no controller is due)
            const World& w = h.world();
            while (w.time() < t - 0.25 * w.dt()) {
              {
                py::gil_scoped_release release;
                h.run_until(std::min(t, w.time() + kStepsBetweenSignals * w.dt()));
              }
              check_signals();
            }
          },
          py::arg("t"))
      .def(
          "broadcast", [to_bytes](ControllerHost& h, const py::bytes& d) { h.broadcast(to_bytes(d)); }, py::arg("data"))
      .def(
          "send_to", [to_bytes](ControllerHost& h, int mod, const py::bytes& d) { h.send_to(mod, to_bytes(d)); },
          py::arg("m"), py::arg("data"))
      .def("take_events", &ControllerHost::take_events)
      .def("alive", &ControllerHost::alive, py::arg("m"))
      .def("has_controller", &ControllerHost::has_controller, py::arg("m"))
      .def("pid", &ControllerHost::pid, py::arg("m"))
      .def("turns", &ControllerHost::turns, py::arg("m"))
      .def("timings", &ControllerHost::timings)
      .def(
          "counters", [](ControllerHost& h, int mod) { return h.comm().counters(mod); }, py::arg("m"))
      .def("shutdown", &ControllerHost::shutdown, py::call_guard<py::gil_scoped_release>());

  m.def("_bare_ode_us_per_step", &bare_ode_us_per_step, py::arg("world"), py::arg("steps"),
        py::arg("same_contacts") = true, py::call_guard<py::gil_scoped_release>());
  m.def("_ode_error_self_test", &ode_error_self_test);
}
