# The installed package works for a consumer project (find_package + link),
# and its pkg-config file is right.
if(NOT GYRO_INSTALL)
  message(STATUS "tests/package: GYRO_INSTALL is off: the installed-package test is skipped")
  return()
endif()
add_test(NAME package.consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DVERSION=${PROJECT_VERSION}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -DCXX=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check.cmake)
set_tests_properties(package.consumer PROPERTIES LABELS "process" TIMEOUT 300)
