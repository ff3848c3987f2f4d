# Host tests of the firmware's portable core (firmware/gyro_drift/src), one
# GoogleTest executable per module, linked against gyro_firmware_core (and,
# through it, libgyro: the wire header and the shared MPU6050 model).
foreach(module bias integrator mpu6050 device model i2c_recovery)
  gyro_add_gtest(test_fw_${module}
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_fw_${module}.cpp
    LIBS gyro_firmware_core)
  target_include_directories(test_fw_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
target_compile_definitions(test_fw_device PRIVATE GYRO_PROJECT_VERSION="${PROJECT_VERSION}")

# docs/protocol.md against gyro/wire.h.
gyro_add_gtest(test_fw_protocol_doc
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_fw_protocol_doc.cpp
  LIBS gyro_firmware_core)
target_compile_definitions(test_fw_protocol_doc PRIVATE GYRO_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
