# SPDX-License-Identifier: MIT
# ussr_set_warnings(target): the project's warning set, plus reproducible floating point
function(ussr_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off)
  if(USSR_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
