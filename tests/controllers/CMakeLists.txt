# SPDX-License-Identifier: MIT
# host C tests of the controller side, plus a check that the protocol header stands alone in C99
add_executable(test_protocol test_protocol.c)
set_target_properties(test_protocol PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(test_protocol PRIVATE ussr::controller)
target_compile_options(test_protocol PRIVATE -Wall -Wextra -Wpedantic)
add_test(NAME protocol COMMAND test_protocol)

add_library(header_protocol OBJECT header_protocol.c)
set_target_properties(header_protocol PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(header_protocol PRIVATE ${PROJECT_SOURCE_DIR}/cpp/controllers/protocol)
target_compile_options(header_protocol PRIVATE -Wall -Wextra -Wpedantic -Werror)
