# gyro_target_warnings(TARGET): the project's warning set, on one target.
# Warnings are set per target (never in global flags) so that third-party code
# and consumers of the installed package are not affected.
function(gyro_target_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion>
    $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-Wall -Wextra -Wpedantic>)
  if(GYRO_WERROR)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Werror>
                                             $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-Werror>)
  endif()
endfunction()
