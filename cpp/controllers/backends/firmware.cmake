# SPDX-License-Identifier: MIT
# The firmware build, under an MCU toolchain file (cmake/toolchains/): for USSR_TARGET, the SDK
# with a board layer per transport (ussr_board_link, ussr_board_local) and the bundled controllers
# as firmware, <name>.<target>.elf (and .hex where the target uses Intel HEX), each checked
# against the part's flash and RAM. The flags come from targets.json, as in ussr compile-controller.
file(READ ${CMAKE_CURRENT_LIST_DIR}/targets.json USSR_JSON)

# json_list(out key...): the JSON array at key... as a CMake list (empty if absent)
function(json_list out)
  string(JSON array ERROR_VARIABLE missing GET ${USSR_JSON} ${ARGN})
  set(items "")
  if(NOT missing)
    string(JSON n LENGTH ${array})
    if(n GREATER 0)
      math(EXPR last "${n} - 1")
      foreach(i RANGE ${last})
        string(JSON item GET ${array} ${i})
        list(APPEND items ${item})
      endforeach()
    endif()
  endif()
  set(${out} ${items} PARENT_SCOPE)
endfunction()

set(target ${USSR_TARGET})
json_list(common_cflags common cflags)
json_list(target_cflags targets ${target} cflags)
json_list(common_ldflags common ldflags)
json_list(target_ldflags targets ${target} ldflags)
json_list(board_sources targets ${target} sources)
string(JSON linker_script ERROR_VARIABLE no_script GET ${USSR_JSON} targets ${target} linker_script)
string(JSON flash GET ${USSR_JSON} targets ${target} flash)
string(JSON ram GET ${USSR_JSON} targets ${target} ram)
string(JSON hex GET ${USSR_JSON} targets ${target} hex)
set(ldflags ${common_ldflags} ${target_ldflags})
if(NOT no_script)
  set(linker_script ${CMAKE_CURRENT_SOURCE_DIR}/${linker_script})
  list(APPEND ldflags -T${linker_script})
endif()

# firmware_flags(target): the target's compile flags, the SDK's warnings, no PIC
function(firmware_flags tgt)
  ussr_c99(${tgt})
  set_target_properties(${tgt} PROPERTIES POSITION_INDEPENDENT_CODE OFF)
  target_compile_options(${tgt} PRIVATE ${common_cflags} ${target_cflags})
endfunction()

foreach(transport link local)
  json_list(transport_sources common transports ${transport})
  add_library(ussr_board_${transport} STATIC ${USSR_SDK_SOURCES} ${transport_sources} ${board_sources})
  target_include_directories(ussr_board_${transport} PUBLIC protocol include PRIVATE src backends/board)
  firmware_flags(ussr_board_${transport})
endforeach()

foreach(name ${USSR_FIRMWARE_CONTROLLERS})
  add_executable(firmware_${name} bundled/${name}.c)
  set_target_properties(firmware_${name} PROPERTIES OUTPUT_NAME ${name}.${target})
  if(NOT no_script)
    set_target_properties(firmware_${name} PROPERTIES LINK_DEPENDS ${linker_script})
  endif()
  firmware_flags(firmware_${name})
  target_link_libraries(firmware_${name} PRIVATE ussr_board_link)
  target_link_options(firmware_${name} PRIVATE ${ldflags})
  add_custom_command(TARGET firmware_${name} POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -DSIZE=${CMAKE_SIZE} -DELF=$<TARGET_FILE:firmware_${name}>
                             -DFLASH=${flash} -DRAM=${ram} -P ${CMAKE_CURRENT_LIST_DIR}/check_size.cmake
                     VERBATIM)
  if(hex)
    add_custom_command(TARGET firmware_${name} POST_BUILD
                       COMMAND ${CMAKE_OBJCOPY} -O ihex -R .eeprom -R .fuse -R .lock -R .signature
                               $<TARGET_FILE:firmware_${name}> ${CMAKE_CURRENT_BINARY_DIR}/${name}.${target}.hex
                       VERBATIM)
  endif()
endforeach()
