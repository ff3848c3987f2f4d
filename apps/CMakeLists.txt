# Each app is a folder with its own CMakeLists.txt; the apps only wire libgyro
# modules to I/O.

# What every app shares (apps/common/include/gyro_apps/): the exit codes and
# the command line's parse (CLI11 subcommands, escaped errors).
find_package(CLI11 CONFIG REQUIRED)
add_library(gyro_apps_common INTERFACE)
target_include_directories(gyro_apps_common INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/common/include")
target_link_libraries(gyro_apps_common INTERFACE gyro::gyro CLI11::CLI11)

foreach(app gyro-report gyro-capture gyro-rig)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${app}/CMakeLists.txt")
    add_subdirectory(${app})
  endif()
endforeach()
