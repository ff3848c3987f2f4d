# Installs the built project into a fresh prefix, then configures, builds and
# runs tests/package/consumer against it, and checks the pkg-config file.
# cmake -DBUILD_DIR=... -DWORK_DIR=... -DSOURCE_DIR=... -DVERSION=... -P check.cmake
# (CXX_FLAGS and LINKER_FLAGS: the build's own, so that a sanitizer build's
# library links into the consumer.)
foreach(var BUILD_DIR WORK_DIR SOURCE_DIR VERSION)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check.cmake: -D${var}= is required")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/build" -G Ninja
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("${WORK_DIR}/build/consumer" "${VERSION}")
message(STATUS "consumer: ${last_output}")

# pkg-config, relocated: the .pc file finds its prefix from where it lies.
file(GLOB_RECURSE pc_files "${prefix}/*/libgyro.pc")
if(NOT pc_files)
  message(FATAL_ERROR "no libgyro.pc installed under ${prefix}")
endif()
list(GET pc_files 0 pc)
get_filename_component(pc_dir "${pc}" DIRECTORY)
set(ENV{PKG_CONFIG_PATH} "${pc_dir}")
run(pkg-config --modversion libgyro)
string(STRIP "${last_output}" pc_version)
if(NOT pc_version STREQUAL VERSION)
  message(FATAL_ERROR "pkg-config says libgyro ${pc_version}, expected ${VERSION}")
endif()
run(pkg-config --cflags libgyro)
string(REGEX MATCH "-I([^ ]+)" _ "${last_output}")
get_filename_component(pc_include "${CMAKE_MATCH_1}" REALPATH)
get_filename_component(want_include "${prefix}/include" REALPATH)
if(NOT pc_include STREQUAL want_include OR NOT EXISTS "${pc_include}/gyro/wire.h")
  message(FATAL_ERROR "pkg-config --cflags does not point into the prefix: ${last_output}")
endif()
message(STATUS "pkg-config: libgyro ${pc_version}")
