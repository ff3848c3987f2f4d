# Fuzz targets (libFuzzer, clang only; the `fuzz` preset configures them):
# every fuzz/fuzz_<name>.cpp is one executable fuzz_<name>, linked with
# -fsanitize=fuzzer and gyro::gyro, whose seed corpus is fuzz/corpus/<name>/.
# The preset compiles everything (libgyro included) with
# -fsanitize=fuzzer-no-link,address,undefined, so coverage reaches the library.
# scripts/fuzz-smoke.sh BUILD_DIR runs each target for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GYRO_BUILD_FUZZ needs clang with libFuzzer: use `cmake --preset fuzz`")
endif()

file(GLOB GYRO_FUZZ_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp")
foreach(src ${GYRO_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE gyro::gyro)
  gyro_target_warnings(${name})
endforeach()
