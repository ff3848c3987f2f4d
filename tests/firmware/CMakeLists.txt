# Host tests of the firmware's portable core (firmware/gyro_drift/src): one
# test file per module, all in one GoogleTest executable test_fw linked against
# gyro_firmware_core (and, through it, libgyro: the wire header and the shared
# MPU6050 model); each file's name (test_fw_<module>) is still a target.
gyro_add_gtest_group(test_fw
  SOURCES test_fw_bias.cpp test_fw_integrator.cpp test_fw_mpu6050.cpp test_fw_device.cpp test_fw_model.cpp
          test_fw_i2c_recovery.cpp test_fw_protocol_doc.cpp
  LIBS gyro_firmware_core)
target_include_directories(test_fw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_property(SOURCE test_fw_device.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             GYRO_PROJECT_VERSION="${PROJECT_VERSION}")
# test_fw_protocol_doc.cpp: docs/protocol.md against gyro/wire.h.
set_property(SOURCE test_fw_protocol_doc.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             GYRO_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
