# Test suites. unit/: one GoogleTest executable per module, named after its
# file (test_<module>.cpp). The other folders (one per area: report, firmware,
# rig, capture, package) register their own suites and process-level tests.
find_package(GTest REQUIRED)
find_package(fmt REQUIRED)
include(GoogleTest)

# The interpreter of the process-level tests: Debian's, which has the
# python3-serial package that scripts/install-deps.sh installs.
find_program(GYRO_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GYRO_PYTHON3)
  find_program(GYRO_PYTHON3 NAMES python3 REQUIRED)
endif()

# The headers every suite parses, precompiled once and shared by all of them
# (parsing gtest.h alone costs each test file about 3 s of CPU). GCC takes a
# precompiled header only when the macros its headers use are defined alike
# (CMake makes a mismatch an error, -Winvalid-pch): so every suite and this
# target link fmt (FMT_SHARED) whether or not the suite prints with it.
add_library(gyro_test_pch OBJECT "${CMAKE_CURRENT_SOURCE_DIR}/pch_anchor.cpp")
target_link_libraries(gyro_test_pch PRIVATE gyro::gyro GTest::gtest fmt::fmt)
gyro_target_warnings(gyro_test_pch)
target_precompile_headers(gyro_test_pch PRIVATE
  <gtest/gtest.h> <fmt/format.h> <algorithm> <cmath> <cstdint> <filesystem> <fstream> <map> <optional>
  <sstream> <string> <string_view> <vector>)

# gyro_add_gtest(NAME SOURCES... [LIBS libs...]): one GoogleTest executable
# of one or more test files, its tests discovered when ctest runs (so
# sanitizer builds do not run them at build time). A suite whose name ends
# in "Slow" (TEST(Mpu6050Slow, ...)) is labelled slow instead of unit: a
# long Monte Carlo or simulated hours, so `ctest -L unit` stays a matter of
# seconds, and the asan preset skips them
# (ASan makes them minutes long; dev runs them). A test that is slow under
# ASan only for the size of its random input keeps running there, smaller
# (unit/sanitizer_scale.h; dev keeps the full size).
function(gyro_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE gyro::gyro GTest::gtest_main fmt::fmt ${ARG_LIBS})
  target_precompile_headers(${name} REUSE_FROM gyro_test_pch)
  gyro_target_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow.*"
                       PROPERTIES LABELS unit)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow.*"
                       PROPERTIES LABELS slow)
endfunction()

# gyro_add_gtest_group(NAME [TARGET_PREFIX prefix] SOURCES... [LIBS libs...]):
# the files' suites in one executable NAME (one link instead of one per file,
# in every build: each link pulled libgyro, gtest and fmt in again), and each
# file's former target kept as one that builds NAME (test_<x>.cpp: target
# <prefix><x>, prefix test_ unless given), so `cmake --build --target
# test_<module>` still works. The ctest names are the suites' (Suite.Test),
# as before. Files sharing an executable need distinct suite names and keep
# their helpers in an unnamed namespace; ctest runs every test in its own
# process, so no test sees another's environment, cwd or signal handlers.
function(gyro_add_gtest_group name)
  cmake_parse_arguments(ARG "" "TARGET_PREFIX" "SOURCES;LIBS" ${ARGN})
  if(NOT DEFINED ARG_TARGET_PREFIX)
    set(ARG_TARGET_PREFIX test_)
  endif()
  gyro_add_gtest(${name} SOURCES ${ARG_SOURCES} LIBS ${ARG_LIBS})
  foreach(src ${ARG_SOURCES})
    get_filename_component(file_name ${src} NAME_WE)
    string(REGEX REPLACE "^test_" "${ARG_TARGET_PREFIX}" file_target "${file_name}")
    add_custom_target(${file_target})
    add_dependencies(${file_target} ${name})
  endforeach()
endfunction()

# Not grouped (measured, bench/ci_time.md): under ASan a test process of one
# executable of all 37 files starts in 0.17 CPU-s instead of 0.03-0.05, and
# ctest starts one per test, which costs more than the 36 links it saves.
file(GLOB GYRO_UNIT_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp")
foreach(src ${GYRO_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  gyro_add_gtest(${name} SOURCES ${src})
endforeach()

# The suites that read tests/fixtures get its absolute path, and only they:
# ccache makes path options such as -I relative to CCACHE_BASEDIR, but hashes
# a -D value as written, so on every suite (and the precompiled header) the
# path made a checkout at another place miss the cache for every test file.
foreach(name test_aggregate test_allan test_campaign test_chi_square)
  target_compile_definitions(${name} PRIVATE GYRO_FIXTURES_DIR="${GYRO_FIXTURES_DIR}")
endforeach()

# The one suite of a libgyro internal (the reader's part workers).
target_include_directories(test_part_workers PRIVATE "${PROJECT_SOURCE_DIR}/libgyro/src")

foreach(area report firmware rig capture package)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt")
    add_subdirectory(${area})
  endif()
endforeach()
