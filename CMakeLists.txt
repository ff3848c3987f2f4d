# gyro-drift: measure and understand the drift of MEMS gyro sensors.
# One project: libgyro (the installable library), the apps, the firmware
# (cross-built for the AVR when avr-gcc is present), the tests and benchmarks.
cmake_minimum_required(VERSION 3.25)
project(gyro-drift
  VERSION 0.1.0
  DESCRIPTION "Measure and understand the drift of MEMS gyro sensors"
  LANGUAGES C CXX)

option(GYRO_BUILD_APPS "Build gyro-report, gyro-capture and gyro-rig" ${PROJECT_IS_TOP_LEVEL})
option(GYRO_BUILD_TESTS "Build the GoogleTest suites and process tests" ${PROJECT_IS_TOP_LEVEL})
option(GYRO_BUILD_FIRMWARE "Cross-build the AVR firmware when avr-gcc is found" ${PROJECT_IS_TOP_LEVEL})
option(GYRO_BUILD_BENCH "Build the benchmarks in bench/" ${PROJECT_IS_TOP_LEVEL})
option(GYRO_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# Off by default, as fmt does: a newer compiler's new warning must not break
# a packager's or a parent project's build; the presets and CI turn it on.
option(GYRO_WERROR "Treat warnings as errors in the project's own targets" OFF)
option(GYRO_INSTALL "Generate the install rules (libgyro's package, the apps, the deployment files)"
       ${PROJECT_IS_TOP_LEVEL})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

include(GNUInstallDirs)
include(GyroWarnings)
include(GyroPython)

# Directory the tests find their recorded inputs in (a compile definition).
set(GYRO_FIXTURES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/tests/fixtures")

add_subdirectory(libgyro)

if(GYRO_BUILD_TESTS)
  enable_testing()
endif()

# The firmware's portable core is host code too (its tests link it); the AVR
# image is an external project with its own toolchain. firmware/firmware.cmake
# owns both.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/firmware/firmware.cmake")
  include(firmware/firmware.cmake)
endif()

if(GYRO_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(GYRO_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(GYRO_PYTHON)
  add_subdirectory(python)
endif()

if(GYRO_BUILD_BENCH AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

if(GYRO_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
