# SPDX-License-Identifier: MIT
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_core module.cpp)
target_link_libraries(_core PRIVATE ussr::core)
target_compile_definitions(_core PRIVATE USSR_VERSION="${PROJECT_VERSION}")
install(TARGETS _core DESTINATION ussr)
# the calibration targets, for `ussr calibrate` (python/ussr/calibration/targets.py finds them here)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/calibration/targets DESTINATION ussr/calibration FILES_MATCHING PATTERN "*.toml")
