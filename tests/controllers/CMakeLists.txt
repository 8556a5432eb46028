# SPDX-License-Identifier: MIT
# host C tests of the controller side: protocol, SDK against a fake simulator, bundled controllers,
# plus checks that each public header stands alone in C99 and that a user's controller builds
# with the one cc line Python uses
add_executable(test_protocol test_protocol.c)
set_target_properties(test_protocol PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(test_protocol PRIVATE ussr::controller)
target_compile_options(test_protocol PRIVATE -Wall -Wextra -Wpedantic)
add_test(NAME protocol COMMAND test_protocol)

add_library(header_protocol OBJECT header_protocol.c)
set_target_properties(header_protocol PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(header_protocol PRIVATE ${PROJECT_SOURCE_DIR}/cpp/controllers/protocol)
target_compile_options(header_protocol PRIVATE -Wall -Wextra -Wpedantic -Werror)

# the learning rule against hand-computed updates
add_executable(test_learning test_learning.c)
set_target_properties(test_learning PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(test_learning PRIVATE ussr::controller m)
target_compile_options(test_learning PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${USSR_WARNINGS_AS_ERRORS}>:-Werror>)
add_test(NAME learning COMMAND test_learning)

# the SDK and the bundled controllers against the fake simulator
foreach(name sdk bundled sdk_mtran)
  add_executable(test_${name} test_${name}.c fake_sim.c)
  set_target_properties(test_${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_link_libraries(test_${name} PRIVATE ussr::controller_host m)
  target_compile_options(test_${name} PRIVATE -Wall -Wextra -Wpedantic
                         $<$<BOOL:${USSR_WARNINGS_AS_ERRORS}>:-Werror>)
endforeach()
add_test(NAME sdk COMMAND test_sdk)
add_test(NAME sdk_mtran COMMAND test_sdk_mtran)
add_test(NAME sdk_bundled COMMAND test_bundled ${USSR_CONTROLLER_BIN_DIR} ${CMAKE_CURRENT_BINARY_DIR}/faulty)
add_dependencies(test_bundled ussr_controllers)

# the controllers that test the host's fault handling: built here for the tests, never installed
# (the Python tests compile the same sources against the installed SDK)
foreach(name crash hang garbage)
  add_executable(faulty_${name} faulty/${name}.c)
  set_target_properties(faulty_${name} PROPERTIES OUTPUT_NAME ${name} RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/faulty
                        C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_link_libraries(faulty_${name} PRIVATE ussr::controller_host)
  target_compile_options(faulty_${name} PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${USSR_WARNINGS_AS_ERRORS}>:-Werror>)
  add_dependencies(test_bundled faulty_${name})
endforeach()

# each public SDK header alone, as C99 and as C++, from the staged (installed-layout) include dir
foreach(header protocol ussr atron learning mtran)
  add_test(NAME sdk_header_${header}
           COMMAND ${CMAKE_C_COMPILER} -std=c99 -pedantic -Wall -Wextra -Werror -fsyntax-only
                   -I${USSR_SDK_BUILD_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/header_${header}.c)
  add_test(NAME sdk_header_${header}_cxx
           COMMAND ${CMAKE_CXX_COMPILER} -x c++ -std=c++17 -pedantic -Wall -Wextra -Werror -fsyntax-only
                   -I${USSR_SDK_BUILD_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/header_${header}.c)
endforeach()

# a user's controller with exactly the cc line of the installed SDK (plus the sanitizers the SDK was
# built with, whose runtime it needs)
add_test(NAME sdk_user_build
         COMMAND ${CMAKE_C_COMPILER} -std=c99 ${USSR_SANITIZE_FLAGS} ${CMAKE_CURRENT_SOURCE_DIR}/user_controller.c
                 -I${USSR_SDK_BUILD_DIR}/include -L${USSR_SDK_BUILD_DIR}/lib -lussr_controller_host
                 -o ${CMAKE_CURRENT_BINARY_DIR}/user_controller)

# the SDK, the board layers and the firmware-capable bundled controllers build as firmware with
# each MCU toolchain file whose compiler is installed: a configure and a build of their own, which
# also fails if a controller does not fit its part (backends/check_size.cmake). Not in a sanitized
# build: the firmware is not (no MCU has the sanitizers' runtime), and the plain build tests the same.
if(USSR_SANITIZE)
  return()
endif()
foreach(pair "atmega128;avr-atmega128;avr-gcc" "cortex-m3;arm-cortex-m3;arm-none-eabi-gcc")
  list(GET pair 0 target)
  list(GET pair 1 toolchain)
  list(GET pair 2 cc)
  find_program(USSR_CC_${toolchain} ${cc})
  if(NOT USSR_CC_${toolchain})
    continue()
  endif()
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/firmware-${target})
  add_test(NAME firmware_configure_${target}
           COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${dir} -G ${CMAKE_GENERATOR}
                   -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/toolchains/${toolchain}.cmake
                   -DUSSR_WARNINGS_AS_ERRORS=ON)
  add_test(NAME firmware_build_${target} COMMAND ${CMAKE_COMMAND} --build ${dir})
  set_tests_properties(firmware_configure_${target} PROPERTIES FIXTURES_SETUP firmware_${target})
  set_tests_properties(firmware_build_${target} PROPERTIES FIXTURES_REQUIRED firmware_${target})
endforeach()
