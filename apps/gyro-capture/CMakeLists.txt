# gyro-capture: the serial capture daemon. The protocol logic is a sans-IO
# library (gyro_capture_core: the session state machine, the poll schedule,
# the reply decoder adapter, the run files, the replay driver), tested
# without a port or a clock; the executable wires it to I/O.
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Boost 1.74 CONFIG REQUIRED)
find_package(Threads REQUIRED)
# The daemon's JSON lines and attach's reading of them (Debian nlohmann-json3-dev).
find_package(nlohmann_json 3 REQUIRED)

add_library(gyro_capture_core STATIC
  src/capture_host.cpp
  src/dir_lock.cpp
  src/file_publish.cpp
  src/live_view.cpp
  src/options.cpp
  src/port.cpp
  src/port_lock.cpp
  src/replay.cpp
  src/reply_decoder.cpp
  src/run_files.cpp
  src/session.cpp
  src/session_config.cpp
  src/stderr_line.cpp
  src/stillness.cpp
  src/stream_session.cpp
  src/usb_adapter.cpp)
target_include_directories(gyro_capture_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gyro_capture_core PUBLIC gyro::gyro fmt::fmt CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
gyro_target_warnings(gyro_capture_core)

# The Asio edge: the port, the timers, the signals.
# The terminal UI: ncursesw.
set(CURSES_NEED_WIDE TRUE)
set(CURSES_NEED_NCURSES TRUE)
find_package(Curses REQUIRED)
add_executable(gyro-capture src/main.cpp src/live.cpp src/live_port.cpp src/live_socket.cpp src/attach.cpp src/tui.cpp src/stream_live.cpp)
target_include_directories(gyro-capture PRIVATE ${CURSES_INCLUDE_DIRS})
target_compile_options(gyro-capture PRIVATE ${CURSES_CFLAGS})
target_link_libraries(gyro-capture PRIVATE gyro_capture_core gyro_apps_common nlohmann_json::nlohmann_json Boost::headers Threads::Threads
                                           ${CURSES_LIBRARIES})
gyro_target_warnings(gyro-capture)

if(GYRO_INSTALL)
  install(TARGETS gyro-capture RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The systemd unit (naming that binary) and the udev rule.
  include(GyroDeployFiles)
endif()
