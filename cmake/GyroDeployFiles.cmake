# GyroDeployFiles.cmake: `cmake --install` puts the deployment files in
# place with the installed paths filled in:
#   docs/gyro-capture.service -> <prefix>/${GYRO_SYSTEMD_UNITDIR}/gyro-capture.service
#   docs/99-gyro-drift.rules  -> <prefix>/${GYRO_UDEV_RULESDIR}/99-gyro-drift.rules
# The unit is configured at install time, not at configure time, so that
# `cmake --install --prefix P` writes ExecStart=P/bin/gyro-capture (the
# binary it really installed) rather than the configure-time prefix. DESTDIR
# is a staging root and stays out of the unit's paths.
# Included from apps/gyro-capture/CMakeLists.txt (the unit runs that binary).
set(GYRO_SYSTEMD_UNITDIR "lib/systemd/system" CACHE STRING
    "Where the systemd unit goes, relative to the install prefix (or absolute)")
set(GYRO_UDEV_RULESDIR "lib/udev/rules.d" CACHE STRING
    "Where the udev rule goes, relative to the install prefix (or absolute)")

set(_gyro_unit_in "${PROJECT_SOURCE_DIR}/docs/gyro-capture.service")
set(_gyro_unit_out "${PROJECT_BINARY_DIR}/deploy/gyro-capture.service")
install(CODE "
  set(CMAKE_INSTALL_FULL_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  if(NOT IS_ABSOLUTE \"\${CMAKE_INSTALL_FULL_BINDIR}\")
    set(CMAKE_INSTALL_FULL_BINDIR \"\${CMAKE_INSTALL_PREFIX}/\${CMAKE_INSTALL_FULL_BINDIR}\")
  endif()
  configure_file(\"${_gyro_unit_in}\" \"${_gyro_unit_out}\" @ONLY)
")
install(FILES "${_gyro_unit_out}" DESTINATION "${GYRO_SYSTEMD_UNITDIR}")
install(FILES "${PROJECT_SOURCE_DIR}/docs/99-gyro-drift.rules" DESTINATION "${GYRO_UDEV_RULESDIR}")
