# Warnings are errors for our own targets; third-party headers are included as SYSTEM.
function(singulate_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wno-deprecated-declarations)
endfunction()
