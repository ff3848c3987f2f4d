# Each app is a folder with its own CMakeLists.txt; the apps only wire libgyro
# modules to I/O.

# The programs' exit codes (apps/common/include/gyro_apps/exit_code.h), shared
# by every app.
add_library(gyro_apps_exit_code INTERFACE)
target_include_directories(gyro_apps_exit_code INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/common/include")

foreach(app gyro-report gyro-capture gyro-rig)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${app}/CMakeLists.txt")
    add_subdirectory(${app})
  endif()
endforeach()
