# SPDX-License-Identifier: MIT
# ussr-fil, the firmware-in-the-loop bridge: libsimavr (Debian libsimavr-dev) on one side, the
# host socket transport of the controller SDK on the other. Built when libsimavr is found
# (USSR_BUILD_FIL=AUTO), required with ON, skipped with OFF.
set(USSR_BUILD_FIL AUTO CACHE STRING "Build the firmware-in-the-loop bridge ussr-fil (AUTO, ON, OFF)")
if(USSR_BUILD_FIL STREQUAL "OFF")
  return()
endif()
pkg_check_modules(SIMAVR IMPORTED_TARGET simavr)
if(NOT SIMAVR_FOUND)
  if(USSR_BUILD_FIL STREQUAL "ON")
    message(FATAL_ERROR "USSR_BUILD_FIL=ON but libsimavr was not found (Debian: libsimavr-dev libelf-dev)")
  endif()
  message(STATUS "ussr-fil: libsimavr not found, firmware in the loop is not built")
  return()
endif()

set(sdk ${PROJECT_SOURCE_DIR}/cpp/controllers)
add_executable(ussr_fil fil.c mcu.c ${sdk}/backends/socket/transport_socket.c ${sdk}/protocol/protocol.c)
set_target_properties(ussr_fil PROPERTIES OUTPUT_NAME ussr-fil C_STANDARD 99 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bin)
target_include_directories(ussr_fil PRIVATE ${sdk}/protocol ${sdk}/src)
# simavr's headers are not -pedantic clean: take them as system headers
target_include_directories(ussr_fil SYSTEM PRIVATE ${SIMAVR_INCLUDE_DIRS})
target_link_libraries(ussr_fil PRIVATE PkgConfig::SIMAVR)
target_compile_options(ussr_fil PRIVATE ${USSR_C_WARNINGS})
if(SKBUILD OR USSR_INSTALL_CONTROLLERS)
  install(TARGETS ussr_fil RUNTIME DESTINATION ussr/firmware/bin)
endif()
