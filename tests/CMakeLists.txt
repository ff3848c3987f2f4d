# Test suites. unit/: one GoogleTest executable per module, named after its
# file (test_<module>.cpp). The other folders (one per area: report, firmware,
# rig, capture, package) register their own process-level tests.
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
target_compile_definitions(gyro_test_pch PRIVATE GYRO_FIXTURES_DIR="${GYRO_FIXTURES_DIR}")
gyro_target_warnings(gyro_test_pch)
target_precompile_headers(gyro_test_pch PRIVATE
  <gtest/gtest.h> <fmt/format.h> <algorithm> <cmath> <cstdint> <filesystem> <fstream> <map> <optional>
  <sstream> <string> <string_view> <vector>)

# gyro_add_gtest(NAME SOURCES... [LIBS libs...]): one GoogleTest executable,
# its tests discovered when ctest runs (so sanitizer builds do not run them at
# build time). A suite whose name ends in "Slow" (TEST(Mpu6050Slow, ...)) is
# labelled slow instead of unit: a long Monte Carlo or simulated hours, so
# `ctest -L unit` stays a matter of seconds, and the asan preset skips them
# (ASan makes them minutes long; dev runs them). A test that is slow under
# ASan only for the size of its random input keeps running there, smaller
# (unit/sanitizer_scale.h; dev keeps the full size).
function(gyro_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE gyro::gyro GTest::gtest_main fmt::fmt ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE GYRO_FIXTURES_DIR="${GYRO_FIXTURES_DIR}")
  target_precompile_headers(${name} REUSE_FROM gyro_test_pch)
  gyro_target_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow.*"
                       PROPERTIES LABELS unit)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow.*"
                       PROPERTIES LABELS slow)
endfunction()

file(GLOB GYRO_UNIT_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp")
foreach(src ${GYRO_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  gyro_add_gtest(${name} SOURCES ${src})
endforeach()

foreach(area report firmware rig capture package)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt")
    add_subdirectory(${area})
  endif()
endforeach()
