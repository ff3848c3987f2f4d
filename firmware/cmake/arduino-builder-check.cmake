# arduino-builder-check.cmake: the ctest firmware_arduino_ide. Compiles the
# exported sketch folder with arduino-builder, the builder of the Arduino IDE
# 1.8 (Debian's arduino-builder package): the IDE's own .ino preprocessing
# (ctags prototype generation), library discovery (Wire) and src/ handling,
# so a sketch that the IDE or arduino-cli would refuse fails here.
# Usage: cmake -DARDUINO_BUILDER=... -DHARDWARE_DIR=/usr/share/arduino/hardware
#          -DSKETCH=.../gyro_drift.ino -DBUILD_PATH=... -P arduino-builder-check.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var ARDUINO_BUILDER HARDWARE_DIR SKETCH BUILD_PATH)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "arduino-builder-check.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT EXISTS "${SKETCH}")
  message(FATAL_ERROR "exported sketch not found: ${SKETCH} (build the gyro_firmware_sketch target)")
endif()
file(REMOVE_RECURSE "${BUILD_PATH}")
file(MAKE_DIRECTORY "${BUILD_PATH}")
execute_process(
  COMMAND "${ARDUINO_BUILDER}" -compile
          -hardware "${HARDWARE_DIR}" -hardware /usr/share/arduino-builder
          -tools /usr/share/arduino-builder
          -fqbn arduino:avr:nano:cpu=atmega328 -ide-version 10819
          -build-path "${BUILD_PATH}"
          -prefs "compiler.cpp.extra_flags=-DDECIMAL_DIG=__DECIMAL_DIG__"
          -prefs "compiler.c.extra_flags=-DDECIMAL_DIG=__DECIMAL_DIG__"
          "${SKETCH}"
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
message("${out}${err}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "Sketch uses")
  message(FATAL_ERROR "arduino-builder did not compile ${SKETCH} (exit ${rc})")
endif()
