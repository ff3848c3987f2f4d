# Benchmarks: built by default (GYRO_BUILD_BENCH), never run by ctest.
# Run them by hand; bench/README.md says how and records the numbers.
add_executable(gyro-bench-log bench_log.cpp)
target_link_libraries(gyro-bench-log PRIVATE gyro::gyro)
gyro_target_warnings(gyro-bench-log)
add_executable(gyro-bench-allan allan_bench.cpp)
target_link_libraries(gyro-bench-allan PRIVATE gyro::gyro)
gyro_target_warnings(gyro-bench-allan)
add_executable(gyro-bench-protocol-replay bench_protocol_replay.cpp)
target_link_libraries(gyro-bench-protocol-replay PRIVATE gyro::gyro)
gyro_target_warnings(gyro-bench-protocol-replay)
