# gyro-rig: the virtual rig (docs/rig.md). Needs Debian's libsimavr-dev (found
# through pkg-config) and libelf-dev; skipped with a message without them.
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(SIMAVR IMPORTED_TARGET simavr)
endif()
find_library(GYRO_LIBELF elf)
if(NOT SIMAVR_FOUND OR NOT GYRO_LIBELF)
  message(STATUS "gyro-rig: libsimavr-dev or libelf-dev not found, gyro-rig is not built")
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

add_library(gyro_rig_core STATIC rig.cpp pty.cpp faults.cpp)
target_include_directories(gyro_rig_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(gyro_rig_core PUBLIC gyro::gyro PkgConfig::SIMAVR ${GYRO_LIBELF} fmt::fmt)
gyro_target_warnings(gyro_rig_core)

add_executable(gyro-rig main.cpp)
target_link_libraries(gyro-rig PRIVATE gyro_rig_core CLI11::CLI11 fmt::fmt)
gyro_target_warnings(gyro-rig)

# Where an installed gyro-rig finds its firmware, relative to its own binary.
set(GYRO_RIG_DATADIR "${CMAKE_INSTALL_DATADIR}/gyro-drift")
file(RELATIVE_PATH GYRO_RIG_DATA_RELDIR "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${GYRO_RIG_DATADIR}")
target_compile_definitions(gyro-rig PRIVATE GYRO_RIG_DATA_RELDIR="${GYRO_RIG_DATA_RELDIR}")
if(GYRO_FIRMWARE_ELF)
  target_compile_definitions(gyro-rig PRIVATE GYRO_RIG_BUILD_FIRMWARE="${GYRO_FIRMWARE_ELF}")
  add_dependencies(gyro-rig ${GYRO_FIRMWARE_TARGET})
  install(FILES "${GYRO_FIRMWARE_ELF}" DESTINATION "${GYRO_RIG_DATADIR}")
endif()
install(TARGETS gyro-rig RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

