# gyro-capture's tests: the session state machine with a fake clock and a
# fake device, the replay path on generated and committed byte streams, and
# process-level tests of the real program.
if(NOT TARGET gyro_capture_core)
  return()
endif()

gyro_add_gtest(test_capture_session SOURCES test_session.cpp LIBS gyro_capture_core)
target_include_directories(test_capture_session PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

gyro_add_gtest(test_capture_port_lock SOURCES test_port_lock.cpp LIBS gyro_capture_core)

gyro_add_gtest(test_capture_stream_session SOURCES test_stream_session.cpp LIBS gyro_capture_core)
gyro_add_gtest(test_capture_session_temperature SOURCES test_session_temperature.cpp LIBS gyro_capture_core)
target_include_directories(test_capture_session_temperature PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The run logs on disk: no-replace publish, no symlink followed, the fsyncs
# (fsync() is interposed in this executable).
gyro_add_gtest(test_capture_run_files SOURCES test_run_files.cpp LIBS gyro_capture_core)

gyro_add_gtest(test_capture_file_publish SOURCES test_file_publish.cpp LIBS gyro_capture_core)

gyro_add_gtest(test_capture_dir_lock SOURCES test_dir_lock.cpp LIBS gyro_capture_core)
gyro_add_gtest(test_capture_session_adapters SOURCES test_session_adapters.cpp LIBS gyro_capture_core)
target_include_directories(test_capture_session_adapters PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

gyro_add_gtest(test_capture_usb_adapter SOURCES test_usb_adapter.cpp LIBS gyro_capture_core)

gyro_add_gtest(test_capture_replay SOURCES test_replay.cpp LIBS gyro_capture_core)
target_include_directories(test_capture_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_capture_replay PRIVATE
  GYRO_CAPTURE_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# The fixture generator (its output is committed in fixtures/).
find_package(CLI11 CONFIG REQUIRED)
add_executable(capture_make_stream make_stream.cpp)
target_link_libraries(capture_make_stream PRIVATE gyro::gyro CLI11::CLI11)
target_include_directories(capture_make_stream PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gyro_target_warnings(capture_make_stream)

# Process-level: the real gyro-capture over the committed fixtures.
add_test(NAME capture_replay_cli
  COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_replay_cli.py
          --capture $<TARGET_FILE:gyro-capture>
          --make-stream $<TARGET_FILE:capture_make_stream>
          --fixtures ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
set_tests_properties(capture_replay_cli PROPERTIES LABELS "process" TIMEOUT 120)

# Process-level: the real gyro-capture on a pty with a fake device
# (fake_device.py): campaign, lock, SIGTERM/SIGKILL, silent device, garbage,
# the port vanishing.
add_test(NAME capture_live_cli
  COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_live_cli.py --capture $<TARGET_FILE:gyro-capture>)
set_tests_properties(capture_live_cli PROPERTIES LABELS "process" TIMEOUT 180)

# Process-level: the files' rules (one campaign per --out directory,
# --raw-out with --resume keeping the earlier recording).
add_test(NAME capture_files_cli
  COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_files_cli.py --capture $<TARGET_FILE:gyro-capture>
          --fixtures ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
set_tests_properties(capture_files_cli PROPERTIES LABELS "process" TIMEOUT 120)
# Process-level: the USB adapter report on a fake sysfs tree (a latency
# timer it cannot lower stops the capture before the first run).
add_test(NAME capture_adapter_cli
  COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_adapter_cli.py --capture $<TARGET_FILE:gyro-capture>)
set_tests_properties(capture_adapter_cli PROPERTIES LABELS "process" TIMEOUT 120)

# Against the virtual rig (the real firmware in simavr), when both are built
# (the asan preset builds no firmware image).
if(TARGET gyro-rig AND GYRO_FIRMWARE_FOUND)
  set(_capture_report_arg "")
  if(TARGET gyro-report)
    set(_capture_report_arg --report $<TARGET_FILE:gyro-report>)
  endif()
  add_test(NAME capture_rig_campaign
    COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_rig_campaign.py
            --capture $<TARGET_FILE:gyro-capture> --rig $<TARGET_FILE:gyro-rig> ${_capture_report_arg})
  set_tests_properties(capture_rig_campaign PROPERTIES LABELS "process;rig" TIMEOUT 400)
  add_test(NAME capture_rig_stillness
    COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_rig_stillness.py
            --capture $<TARGET_FILE:gyro-capture> --rig $<TARGET_FILE:gyro-rig>)
  set_tests_properties(capture_rig_stillness PROPERTIES LABELS "process;rig" TIMEOUT 180)
  # Simulated USB adapters (gyro-rig --adapter): ftdi:16, ftdi:1, ch340.
  add_test(NAME capture_rig_adapters
    COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_rig_adapters.py
            --capture $<TARGET_FILE:gyro-capture> --rig $<TARGET_FILE:gyro-rig>)
  set_tests_properties(capture_rig_adapters PROPERTIES LABELS "process;rig" TIMEOUT 300)
  add_test(NAME capture_stream_cli
    COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_stream_cli.py
            --capture $<TARGET_FILE:gyro-capture> --rig $<TARGET_FILE:gyro-rig> ${_capture_report_arg})
  set_tests_properties(capture_stream_cli PROPERTIES LABELS "process;rig" TIMEOUT 240)
  # --channels: the IMU stream (M) into its file.
  add_test(NAME capture_rig_imu_stream
    COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_rig_imu_stream.py
            --capture $<TARGET_FILE:gyro-capture> --rig $<TARGET_FILE:gyro-rig>)
  set_tests_properties(capture_rig_imu_stream PROPERTIES LABELS "process;rig" TIMEOUT 180)
  # The rate stream at 1, 2 and 5 ms, then allan with its defaults: the fit
  # above the DLPF's bend, from the file's header (issue 17). 3 x 30 simulated s:
  # minutes of wall time on a loaded machine, so labelled slow.
  if(TARGET gyro-report)
    add_test(NAME capture_rig_stream_allan
      COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_rig_stream_allan.py
              --capture $<TARGET_FILE:gyro-capture> --rig $<TARGET_FILE:gyro-rig> ${_capture_report_arg})
    set_tests_properties(capture_rig_stream_allan PROPERTIES LABELS "process;rig;slow" TIMEOUT 900)
  endif()
  # A sped-up warm-up recorded as an IMU stream: gyro-report temp recovers the
  # rig's --temp-coeff, recommend --warmup its wait.
  add_test(NAME capture_rig_warmup
    COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_rig_warmup.py
            --capture $<TARGET_FILE:gyro-capture> --rig $<TARGET_FILE:gyro-rig> ${_capture_report_arg})
  set_tests_properties(capture_rig_warmup PROPERTIES LABELS "process;rig" TIMEOUT 240)
  # The IMU stream at 1 kHz into gyro-report allan --kalibr: the model's
  # gyro and accelerometer noise densities recovered, the imu.yaml.
  add_test(NAME capture_rig_imu_allan
    COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_rig_imu_allan.py
            --capture $<TARGET_FILE:gyro-capture> --rig $<TARGET_FILE:gyro-rig> ${_capture_report_arg})
  set_tests_properties(capture_rig_imu_allan PROPERTIES LABELS "process;rig" TIMEOUT 300)
endif()

# The terminal UI in a real terminal (tmux).
add_test(NAME capture_tui
  COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_tui.py --capture $<TARGET_FILE:gyro-capture>)
set_tests_properties(capture_tui PROPERTIES LABELS "process" TIMEOUT 120)

# The daemon: JSON lines on a Unix socket, several clients, attach in tmux;
# the socket's path, mode, --max-clients and a low RLIMIT_NOFILE.
add_test(NAME capture_daemon
  COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_daemon.py --capture $<TARGET_FILE:gyro-capture>)
set_tests_properties(capture_daemon PROPERTIES LABELS "process" TIMEOUT 180)

# The daemon's clients that stop reading (dropped; never delay SIGTERM or the
# end of a campaign): waits for the kernel's socket buffers to fill.
add_test(NAME capture_daemon_stuck
  COMMAND ${GYRO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_daemon.py --capture $<TARGET_FILE:gyro-capture>
          --part stuck)
set_tests_properties(capture_daemon_stuck PROPERTIES LABELS "process" TIMEOUT 180)
