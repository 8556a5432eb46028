# SPDX-License-Identifier: MIT
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_core module.cpp protocol.cpp)
target_link_libraries(_core PRIVATE ussr::core)
# the wire codec is compiled into the core; its header is the controller side's
target_include_directories(_core PRIVATE ${PROJECT_SOURCE_DIR}/cpp/controllers/protocol)
# the commit the extension is built from ("-dirty" with uncommitted changes), for results' provenance;
# CMake configures again whenever git's index changes, so a persistent build dir stays current
find_package(Git QUIET)
set(USSR_BUILD_ID "unknown")
if(GIT_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE USSR_BUILD_ID OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/.git/index ${PROJECT_SOURCE_DIR}/.git/HEAD)
endif()
target_compile_definitions(_core PRIVATE USSR_VERSION="${PROJECT_VERSION}" USSR_BUILD_ID="${USSR_BUILD_ID}")
install(TARGETS _core DESTINATION ussr)
# the calibration targets, for `ussr calibrate` (python/ussr/calibration/targets.py finds them here)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/calibration/targets DESTINATION ussr/calibration FILES_MATCHING PATTERN "*.toml")
