// The one source of gyro_test_pch (tests/CMakeLists.txt): CMake builds the
// suites' shared precompiled header with this target, which needs a source.
