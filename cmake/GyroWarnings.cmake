# gyro_target_warnings(TARGET): the project's warning set, on one target.
# Warnings are set per target (never in global flags) so that third-party code
# and consumers of the installed package are not affected.
function(gyro_target_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion>
    $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-Wall -Wextra -Wpedantic>)
  # GCC 12 at -O3 (a default Release build) warns -Wrestrict inside
  # libstdc++'s std::string operator+ (GCC bug 105329, fixed in 13): false
  # positives in code that is not ours, so off for that compiler.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>)
  endif()
  if(GYRO_WERROR)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Werror>
                                             $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-Werror>)
  endif()
endfunction()
