# The project's warning set. SACO_WERROR=ON (the CI's release pass) makes every warning an error.
option(SACO_WERROR "Treat compiler warnings as errors" OFF)
function(saco_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                           -Wno-sign-conversion)
    # GCC 12's -Wrestrict reports std::string concatenation inside libstdc++ itself
    # (char_traits.h, GCC bug 105651, fixed in GCC 13): not a finding in saco's code.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(${target} PRIVATE -Wno-restrict)
    endif()
    if(SACO_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()
