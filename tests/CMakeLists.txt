# Test suites. unit/: one GoogleTest executable per module, named after its
# file (test_<module>.cpp). The other folders (one per area: report, firmware,
# rig, capture, package) register their own process-level tests.
find_package(GTest REQUIRED)
include(GoogleTest)

# The interpreter of the process-level tests: Debian's, which has the
# python3-serial package that scripts/install-deps.sh installs.
find_program(GYRO_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GYRO_PYTHON3)
  find_program(GYRO_PYTHON3 NAMES python3 REQUIRED)
endif()

# gyro_add_gtest(NAME SOURCES... [LIBS libs...]): one GoogleTest executable,
# its tests discovered when ctest runs (so sanitizer builds do not run them at
# build time).
function(gyro_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE gyro::gyro GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE GYRO_FIXTURES_DIR="${GYRO_FIXTURES_DIR}")
  gyro_target_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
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
