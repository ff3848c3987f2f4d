# Each app is a folder with its own CMakeLists.txt; the apps only wire libgyro
# modules to I/O.
foreach(app gyro-report gyro-capture gyro-rig)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${app}/CMakeLists.txt")
    add_subdirectory(${app})
  endif()
endforeach()
