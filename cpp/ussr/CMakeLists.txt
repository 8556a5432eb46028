# SPDX-License-Identifier: MIT
# the calibrated parameters (calibration/parameters/*.toml) compiled into the core; world first,
# since it names the ground material the others may refer to
set(USSR_PARAMETER_FILES calibration/parameters/world.toml calibration/parameters/atron.toml
                         calibration/parameters/mtran.toml)
set(USSR_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/parameters_embedded.cpp)
list(TRANSFORM USSR_PARAMETER_FILES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE USSR_PARAMETER_PATHS)
string(REPLACE ";" "," USSR_PARAMETER_LIST "${USSR_PARAMETER_FILES}")
add_custom_command(
  OUTPUT ${USSR_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${USSR_EMBEDDED} -DROOT=${PROJECT_SOURCE_DIR} -DFILES=${USSR_PARAMETER_LIST}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_parameters.cmake
  DEPENDS ${USSR_PARAMETER_PATHS} ${PROJECT_SOURCE_DIR}/cmake/embed_parameters.cmake
  COMMENT "Embedding calibration parameters" VERBATIM)
# toml++ (Debian libtomlplusplus-dev), used header-only by the parameter loader
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)

add_library(ussr_core STATIC
  src/error.cpp
  src/ode_guard.cpp
  src/module_types.cpp
  src/module_spec.cpp
  src/lattice.cpp
  src/model.cpp
  src/xml_util.cpp
  src/description.cpp
  src/description_terrain.cpp
  src/heightfield_io.cpp
  src/terrain.cpp
  src/legacy.cpp
  src/world.cpp
  src/world_build.cpp
  src/world_clusters.cpp
  src/world_motors.cpp
  src/world_latches.cpp
  src/collision.cpp
  src/world_terrain.cpp
  src/world_queries.cpp
  src/solver.cpp
  src/servo.cpp
  src/frames.cpp
  src/behaviour.cpp
  src/bench_bare.cpp
  src/comm.cpp
  src/parameters.cpp
  ${USSR_EMBEDDED}
  server/endpoint.cpp
  server/process.cpp
  server/handshake.cpp
  server/controller_link.cpp
  server/scheduler.cpp
  server/host.cpp
  # the wire protocol's encode/decode, shared with the controller SDK
  ${PROJECT_SOURCE_DIR}/cpp/controllers/protocol/protocol.c
)
add_library(ussr::core ALIAS ussr_core)
target_include_directories(ussr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/server
                                             ${PROJECT_SOURCE_DIR}/cpp/controllers/protocol)
target_link_libraries(ussr_core PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ODE pugixml::pugixml PNG::PNG)
target_include_directories(ussr_core SYSTEM PRIVATE ${TOMLPP_INCLUDE_DIR})
ussr_set_warnings(ussr_core)
