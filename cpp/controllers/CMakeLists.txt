# SPDX-License-Identifier: MIT
# The controller side: C99, no ODE, no Python; builds with host and MCU toolchains.
#   ussr_controller       protocol + portable SDK core, no transport (MCU builds add their own)
#   ussr_controller_host  the same plus the POSIX socket transport: what host controllers link
#   ussr_ctl_<name>       the bundled controllers, built into <build>/cpp/controllers/bin/<name>
# The build tree also mirrors the installed SDK in <build>/cpp/controllers/sdk/{include,lib}.
option(USSR_INSTALL_CONTROLLERS "Install the controllers and SDK as in the wheel, without SKBUILD" OFF)

set(USSR_SDK_HEADERS include/ussr/ussr.h include/ussr/atron.h include/ussr/learning.h include/ussr/mtran.h include/ussr/reconfig.h)
set(USSR_SDK_SOURCES protocol/protocol.c src/session.c src/args.c src/text.c src/random.c src/sensors.c src/motion.c src/atron.c
    src/learning.c src/reconfig.c src/mtran.c)
set(USSR_C_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion -Wstrict-prototypes
    -Wmissing-prototypes -ffp-contract=off $<$<BOOL:${USSR_WARNINGS_AS_ERRORS}>:-Werror>)

# ussr_c99(target): strict C99 and the controller warning set
function(ussr_c99 target)
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                        POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE ${USSR_C_WARNINGS})
endfunction()

# the bundled controllers: every bundled/NAME.c (a new one needs no line here), and all of them are
# firmware too but those listed as host only (gait is an M-TRAN's; the fault-handling test
# controllers live in tests/controllers/faulty)
file(GLOB bundled_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bundled/*.c)
set(USSR_BUNDLED_CONTROLLERS "")
foreach(source ${bundled_sources})
  get_filename_component(name ${source} NAME_WE)
  list(APPEND USSR_BUNDLED_CONTROLLERS ${name})
endforeach()
set(USSR_HOST_ONLY_CONTROLLERS gait)
set(USSR_FIRMWARE_CONTROLLERS ${USSR_BUNDLED_CONTROLLERS})
list(REMOVE_ITEM USSR_FIRMWARE_CONTROLLERS ${USSR_HOST_ONLY_CONTROLLERS})

# under an MCU toolchain file (cmake/toolchains/), the firmware build instead
if(CMAKE_CROSSCOMPILING)
  include(backends/firmware.cmake)
  return()
endif()

# the portable library
add_library(ussr_controller STATIC ${USSR_SDK_SOURCES})
add_library(ussr::controller ALIAS ussr_controller)
target_include_directories(ussr_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/protocol
                                                  ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
ussr_c99(ussr_controller)

# the host library: one archive with everything, so users link a single -lussr_controller_host
add_library(ussr_controller_host STATIC ${USSR_SDK_SOURCES} backends/socket/transport_socket.c)
add_library(ussr::controller_host ALIAS ussr_controller_host)
target_include_directories(ussr_controller_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/protocol
                                                       ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(ussr_controller_host PROPERTIES
                      ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/sdk/lib)
ussr_c99(ussr_controller_host)

# the installed header layout, mirrored in the build tree (re-copied when a header changes)
foreach(header ${USSR_SDK_HEADERS})
  configure_file(${header} ${CMAKE_CURRENT_BINARY_DIR}/sdk/${header} COPYONLY)
endforeach()
configure_file(protocol/protocol.h ${CMAKE_CURRENT_BINARY_DIR}/sdk/include/protocol.h COPYONLY)
set(USSR_SDK_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR}/sdk CACHE INTERNAL "staged controller SDK")

# the bundled controllers, built for the host
set(USSR_CONTROLLER_BIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/bin CACHE INTERNAL "bundled controllers")
foreach(name ${USSR_BUNDLED_CONTROLLERS})
  add_executable(ussr_ctl_${name} bundled/${name}.c)
  target_link_libraries(ussr_ctl_${name} PRIVATE ussr_controller_host m)
  set_target_properties(ussr_ctl_${name} PROPERTIES OUTPUT_NAME ${name}
                        RUNTIME_OUTPUT_DIRECTORY ${USSR_CONTROLLER_BIN_DIR})
  ussr_c99(ussr_ctl_${name})
  list(APPEND USSR_BUNDLED_TARGETS ussr_ctl_${name})
endforeach()
add_custom_target(ussr_controllers DEPENDS ussr_controller ussr_controller_host ${USSR_BUNDLED_TARGETS})

# the wheel: controllers in ussr/controllers/bin, the SDK in ussr/sdk (paths relative to platlib)
if(SKBUILD OR USSR_INSTALL_CONTROLLERS)
  install(TARGETS ${USSR_BUNDLED_TARGETS} RUNTIME DESTINATION ussr/controllers/bin)
  install(FILES ${USSR_SDK_HEADERS} DESTINATION ussr/sdk/include/ussr)
  install(FILES protocol/protocol.h DESTINATION ussr/sdk/include)
  install(TARGETS ussr_controller_host ARCHIVE DESTINATION ussr/sdk/lib)
  # for MCU builds (ussr compile-controller, firmware in the loop): the portable sources, the board
  # layers with targets.json, and the sources of the firmware-capable bundled controllers
  install(FILES ${USSR_SDK_SOURCES} src/sdk.h src/transport.h DESTINATION ussr/sdk/src)
  install(DIRECTORY backends/board backends/atmega128 backends/cortex-m3 DESTINATION ussr/sdk/backends)
  install(FILES backends/targets.json DESTINATION ussr/sdk)
  list(TRANSFORM USSR_FIRMWARE_CONTROLLERS APPEND .c OUTPUT_VARIABLE firmware_sources)
  list(TRANSFORM firmware_sources PREPEND bundled/)
  install(FILES ${firmware_sources} DESTINATION ussr/controllers/src)
endif()
