# SPDX-License-Identifier: MIT
# The ATRON's MCU, an Atmel ATmega128 (avr-gcc and avr-libc; Debian gcc-avr binutils-avr avr-libc):
#   cmake -S . -B build/atmega128 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/avr-atmega128.cmake
#   cmake --build build/atmega128    # the SDK, the board layer and the bundled controllers as firmware
set(USSR_TARGET atmega128)
set(CMAKE_SYSTEM_PROCESSOR avr)
include(${CMAKE_CURRENT_LIST_DIR}/ussr-mcu.cmake)
