# libgyro: the installable library. Every module is a header in
# include/gyro/ and (unless header-only) one .cpp in src/.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(FastFloat CONFIG REQUIRED)  # header-only, the log reader's number parser
find_package(Threads REQUIRED)           # the Allan deviation shares its chunks among threads

# Sources are globbed so that a module is one header + one source file and
# nothing else to register.
file(GLOB GYRO_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB GYRO_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/gyro/*.h")

add_library(gyro ${GYRO_SOURCES} ${GYRO_HEADERS})
add_library(gyro::gyro ALIAS gyro)
set_target_properties(gyro PROPERTIES
  OUTPUT_NAME gyro
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME gyro)
target_compile_features(gyro PUBLIC cxx_std_20)
target_include_directories(gyro PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gyro PRIVATE Eigen3::Eigen fmt::fmt FastFloat::fast_float Threads::Threads)
target_compile_definitions(gyro PRIVATE GYRO_VERSION_STRING="${PROJECT_VERSION}")
gyro_target_warnings(gyro)
# The sensor model must give the same numbers for a seed with every compiler
# and -march (gyro/sensor_model.h): no fused multiply-adds in its sources.
set_source_files_properties(src/sensor_model.cpp src/mpu6050.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")
# The Allan deviation's kernel clones for FMA targets fuse d * d + acc (see
# adev_simd.h); the baseline build has no FMA, so nothing else changes.
set_source_files_properties(src/adev_kernel.cpp src/adev_rate_kernel.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=fast>")

# --- install: headers, library, CMake package, pkg-config ---------------------
if(GYRO_INSTALL)
  include(CMakePackageConfigHelpers)
  set(GYRO_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/libgyro")

  install(TARGETS gyro EXPORT libgyroTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/gyro DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT libgyroTargets NAMESPACE gyro:: DESTINATION ${GYRO_CMAKE_DIR})

  configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/libgyroConfig.cmake.in"
    "${CMAKE_CURRENT_BINARY_DIR}/libgyroConfig.cmake"
    INSTALL_DESTINATION ${GYRO_CMAKE_DIR})
  write_basic_package_version_file(
    "${CMAKE_CURRENT_BINARY_DIR}/libgyroConfigVersion.cmake"
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES
    "${CMAKE_CURRENT_BINARY_DIR}/libgyroConfig.cmake"
    "${CMAKE_CURRENT_BINARY_DIR}/libgyroConfigVersion.cmake"
    DESTINATION ${GYRO_CMAKE_DIR})

  file(RELATIVE_PATH GYRO_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
  configure_file("${PROJECT_SOURCE_DIR}/cmake/libgyro.pc.in"
                 "${CMAKE_CURRENT_BINARY_DIR}/libgyro.pc" @ONLY)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/libgyro.pc"
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
