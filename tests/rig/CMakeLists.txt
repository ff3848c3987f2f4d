# tests/rig: gyro-rig's tests. A unit suite of its fault parsing, and the
# process-level tests: the real firmware ELF in the rig, talked to by
# Debian's python3-serial (test_rig.py, one ctest per test class) and by
# libgyro's FrameDecoder (test_rig_decoder.cpp). Skipped without gyro-rig or
# without the firmware image.
if(NOT TARGET gyro-rig)
  message(STATUS "tests/rig: gyro-rig is not built, its tests are skipped")
  return()
endif()

# The fault parser, the USB adapter models, the lag meter and --rotate: one
# executable test_rig (each file's name is still a target).
gyro_add_gtest_group(test_rig
  SOURCES test_rig_faults.cpp test_rig_adapter_model.cpp test_rig_lag_meter.cpp test_rig_rotation_option.cpp
  LIBS gyro_rig_core)

if(NOT GYRO_FIRMWARE_ELF)
  message(STATUS "tests/rig: no firmware image, the process-level rig tests are skipped")
  return()
endif()

gyro_add_gtest(test_rig_decoder SOURCES test_rig_decoder.cpp)
target_compile_definitions(test_rig_decoder PRIVATE
  GYRO_RIG_EXE="$<TARGET_FILE:gyro-rig>" GYRO_RIG_FIRMWARE="${GYRO_FIRMWARE_ELF}")
add_dependencies(test_rig_decoder gyro-rig)

foreach(case PaperExchange Identify ExtendedFrame Recalibration StillMinute Bridge Faults Imu Baud Unpaced)
  add_test(NAME rig_${case}
    COMMAND ${GYRO_PYTHON3} -m unittest -v test_rig.${case}
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
  set_tests_properties(rig_${case} PROPERTIES
    ENVIRONMENT "GYRO_RIG=$<TARGET_FILE:gyro-rig>;GYRO_FIRMWARE_ELF=${GYRO_FIRMWARE_ELF};PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300
    LABELS "rig;process")
endforeach()
set_tests_properties(rig_StillMinute PROPERTIES LABELS "rig;process;slow")
# gyro-report replay-protocol on the truth log against a live run (test_rig_replay.py).
add_test(NAME rig_ReplayProtocol
  COMMAND ${GYRO_PYTHON3} -m unittest -v test_rig_replay.ReplayProtocol
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
set_tests_properties(rig_ReplayProtocol PROPERTIES
  ENVIRONMENT "GYRO_RIG=$<TARGET_FILE:gyro-rig>;GYRO_FIRMWARE_ELF=${GYRO_FIRMWARE_ELF};GYRO_REPORT=$<TARGET_FILE:gyro-report>;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300
  LABELS "rig;process")
