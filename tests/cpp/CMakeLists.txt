# SPDX-License-Identifier: MIT
find_path(DOCTEST_INCLUDE_DIR doctest/doctest.h REQUIRED)
# doctest's main, compiled once and linked into every test (compiled into each, it was a third of the
# sanitized build's time)
add_library(ussr_test_main OBJECT test_main.cpp)
target_include_directories(ussr_test_main PRIVATE ${DOCTEST_INCLUDE_DIR})
ussr_set_warnings(ussr_test_main)
# one executable per core area, linked to the static core (tests may reach internals)
foreach(area lattice description world comm limits mtran parameters frames servo solver scale terrain scheduler
             handshake)
  add_executable(test_${area} test_${area}.cpp)
  target_include_directories(test_${area} PRIVATE ${DOCTEST_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/cpp/ussr/src
                             ${PROJECT_SOURCE_DIR}/cpp/ussr/server ${PROJECT_SOURCE_DIR}/cpp/controllers/protocol)
  target_link_libraries(test_${area} PRIVATE ussr_test_main ussr::core PkgConfig::ODE)
  target_compile_definitions(test_${area} PRIVATE USSR_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
  ussr_set_warnings(test_${area})
  add_test(NAME ${area} COMMAND test_${area})
endforeach()
