# SPDX-License-Identifier: MIT
add_library(ussr_core STATIC
  src/error.cpp
  src/ode_guard.cpp
  src/module_types.cpp
  src/module_spec.cpp
  src/lattice.cpp
  src/model.cpp
  src/xml_util.cpp
  src/description.cpp
  src/legacy.cpp
  src/world.cpp
  src/behaviour.cpp
  src/bench_bare.cpp
  src/comm.cpp
  server/endpoint.cpp
  server/process.cpp
  server/host.cpp
  # the wire protocol's encode/decode, shared with the controller SDK
  ${PROJECT_SOURCE_DIR}/cpp/controllers/protocol/protocol.c
)
add_library(ussr::core ALIAS ussr_core)
target_include_directories(ussr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/server
                                             ${PROJECT_SOURCE_DIR}/cpp/controllers/protocol)
target_link_libraries(ussr_core PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ODE pugixml::pugixml)
ussr_set_warnings(ussr_core)
