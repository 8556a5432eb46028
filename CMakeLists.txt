# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.18)
project(ussr VERSION 0.1.0 LANGUAGES C)

option(USSR_BUILD_TESTS "Build the C++ tests (ctest)" ${PROJECT_IS_TOP_LEVEL})
option(USSR_BUILD_PYTHON "Build the pybind11 extension ussr._core" OFF)
option(USSR_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(USSR_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_STANDARD 99)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(cmake/warnings.cmake)

# under an MCU toolchain file (cmake/toolchains/): the controller side only, as firmware
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(cpp/controllers)
  return()
endif()
enable_language(CXX)

# USSR_SANITIZE: AddressSanitizer (with LeakSanitizer) and UBSan, compiled and linked into every host
# target: the core, the SDK and its codec, the bundled controllers, the tests (scripts/test.sh, build/asan;
# docs/reliability.md). Undefined behaviour is fatal, not a warning. A Python extension built so would
# need libasan preloaded: the sanitized build is for ctest.
set(USSR_SANITIZE_FLAGS "")
if(USSR_SANITIZE)
  set(USSR_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${USSR_SANITIZE_FLAGS})
  add_link_options(${USSR_SANITIZE_FLAGS})
endif()

# dependencies of the core: ODE (double precision, Debian libode-dev), Eigen, pugixml, libpng (height
# fields from grayscale images)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(pugixml REQUIRED)
find_package(PNG REQUIRED)

add_subdirectory(cpp/controllers)
add_subdirectory(cpp/ussr)
add_subdirectory(cpp/fil)

if(SKBUILD OR USSR_BUILD_PYTHON)
  add_subdirectory(cpp/bindings)
endif()

if(USSR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
  add_subdirectory(tests/controllers)
endif()
