# SPDX-License-Identifier: MIT
# The controller side: C99, no ODE, no Python; builds with host and MCU toolchains.
add_library(ussr_controller STATIC protocol/protocol.c)
add_library(ussr::controller ALIAS ussr_controller)
set_target_properties(ussr_controller PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(ussr_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/protocol)
target_compile_options(ussr_controller PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off
                       $<$<BOOL:${USSR_WARNINGS_AS_ERRORS}>:-Werror>)
