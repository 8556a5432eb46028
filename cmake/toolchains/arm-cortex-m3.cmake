# SPDX-License-Identifier: MIT
# A generic ARM Cortex-M3 (arm-none-eabi-gcc and newlib; Debian gcc-arm-none-eabi
# binutils-arm-none-eabi libnewlib-arm-none-eabi), the stand-in for M-TRAN III's CPUs:
#   cmake -S . -B build/cortex-m3 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-cortex-m3.cmake
#   cmake --build build/cortex-m3
set(USSR_TARGET cortex-m3)
set(CMAKE_SYSTEM_PROCESSOR arm)
include(${CMAKE_CURRENT_LIST_DIR}/ussr-mcu.cmake)
