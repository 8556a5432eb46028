# SPDX-License-Identifier: MIT
# cmake -DSIZE=<size tool> -DELF=<firmware> -DFLASH=<bytes> -DRAM=<bytes> -P check_size.cmake
# Print the firmware's text, data and bss against the part's flash and RAM; fail if it does not fit.
execute_process(COMMAND ${SIZE} ${ELF} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${SIZE} ${ELF} failed")
endif()
string(REGEX MATCH "\n *([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)" line "${out}")
math(EXPR used_flash "${CMAKE_MATCH_1} + ${CMAKE_MATCH_2}")
math(EXPR used_ram "${CMAKE_MATCH_2} + ${CMAKE_MATCH_3}")
get_filename_component(name ${ELF} NAME)
message(STATUS "${name}: text ${CMAKE_MATCH_1}, data ${CMAKE_MATCH_2}, bss ${CMAKE_MATCH_3}: "
               "flash ${used_flash} of ${FLASH}, RAM ${used_ram} of ${RAM} bytes")
if(used_flash GREATER FLASH OR used_ram GREATER RAM)
  message(FATAL_ERROR "${name} does not fit: flash ${used_flash} of ${FLASH}, RAM ${used_ram} of ${RAM} bytes")
endif()
