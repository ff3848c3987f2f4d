# gyro-rig: the virtual rig (docs/rig.md). Needs Debian's libsimavr-dev (found
# through pkg-config) and libelf-dev; skipped with a message without them.
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(SIMAVR IMPORTED_TARGET simavr)
endif()
find_library(GYRO_LIBELF elf)
# The static libsimavr is linked when present: simavr calls itself through the
# PLT for every instruction otherwise (about 15 % of the run time).
find_library(GYRO_LIBSIMAVR_STATIC NAMES libsimavr.a HINTS ${SIMAVR_LIBRARY_DIRS})
find_library(GYRO_LIBZ z)
if(NOT SIMAVR_FOUND OR NOT GYRO_LIBELF)
  message(STATUS "gyro-rig: libsimavr-dev or libelf-dev not found, gyro-rig is not built")
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

add_library(gyro_rig_core STATIC rig.cpp pty.cpp faults.cpp usb_adapter_model.cpp lag_meter.cpp
                                 rotation_option.cpp)
target_include_directories(gyro_rig_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_include_directories(gyro_rig_core SYSTEM PUBLIC ${SIMAVR_INCLUDE_DIRS})
if(GYRO_LIBSIMAVR_STATIC AND GYRO_LIBZ)
  target_link_libraries(gyro_rig_core PUBLIC gyro::gyro ${GYRO_LIBSIMAVR_STATIC} ${GYRO_LIBELF} ${GYRO_LIBZ} fmt::fmt)
else()
  target_link_libraries(gyro_rig_core PUBLIC gyro::gyro PkgConfig::SIMAVR ${GYRO_LIBELF} fmt::fmt)
endif()
gyro_target_warnings(gyro_rig_core)

add_executable(gyro-rig main.cpp)
target_link_libraries(gyro-rig PRIVATE gyro_rig_core gyro_apps_common CLI11::CLI11 fmt::fmt)
gyro_target_warnings(gyro-rig)

# Where an installed gyro-rig finds its firmware, relative to its own binary.
set(GYRO_RIG_DATADIR "${CMAKE_INSTALL_DATADIR}/gyro-drift")
file(RELATIVE_PATH GYRO_RIG_DATA_RELDIR "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${GYRO_RIG_DATADIR}")
target_compile_definitions(gyro-rig PRIVATE GYRO_RIG_DATA_RELDIR="${GYRO_RIG_DATA_RELDIR}")
if(GYRO_FIRMWARE_ELF)
  target_compile_definitions(gyro-rig PRIVATE GYRO_RIG_BUILD_FIRMWARE="${GYRO_FIRMWARE_ELF}")
  add_dependencies(gyro-rig ${GYRO_FIRMWARE_TARGET})
  if(GYRO_INSTALL)
    install(FILES "${GYRO_FIRMWARE_ELF}" DESTINATION "${GYRO_RIG_DATADIR}")
  endif()
endif()
if(GYRO_INSTALL)
  install(TARGETS gyro-rig RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

