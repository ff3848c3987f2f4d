# firmware.cmake: the firmware's part of the top-level build (included by the
# root CMakeLists.txt).
#   gyro_firmware_core   host library of the portable core
#                        (firmware/gyro_drift/src), linked by tests/firmware
#   gyro_firmware_sketch exports the self-contained Arduino sketch folder to
#                        ${GYRO_FIRMWARE_SKETCH_DIR} (open that in the IDE)
#   gyro_firmware_avr    (GYRO_BUILD_FIRMWARE and avr-gcc found) the AVR image,
#                        an ExternalProject of firmware/CMakeLists.txt, built
#                        by default; results in the variables
#                          GYRO_FIRMWARE_ELF, GYRO_FIRMWARE_HEX  full paths
#                          GYRO_FIRMWARE_TARGET  the target to depend on
#                          GYRO_FIRMWARE_FOUND   ON when the image is built
#                        and the ctest test firmware_size.
set(GYRO_FIRMWARE_DIR "${CMAKE_CURRENT_LIST_DIR}")
set(GYRO_FIRMWARE_SKETCH_SRC "${GYRO_FIRMWARE_DIR}/gyro_drift")
set(GYRO_FIRMWARE_SKETCH_DIR "${CMAKE_BINARY_DIR}/firmware/sketch/gyro_drift")

# --- the portable core on the host ----------------------------------------------
file(GLOB GYRO_FIRMWARE_CORE_SOURCES CONFIGURE_DEPENDS "${GYRO_FIRMWARE_SKETCH_SRC}/src/*.cpp")
add_library(gyro_firmware_core STATIC ${GYRO_FIRMWARE_CORE_SOURCES})
target_include_directories(gyro_firmware_core PUBLIC "${GYRO_FIRMWARE_SKETCH_SRC}/src")
# gyro::gyro provides the include path of the shared headers (gyro/wire.h,
# gyro/mpu6050_registers.h, gyro/yaw_integrator.h).
target_link_libraries(gyro_firmware_core PUBLIC gyro::gyro)
gyro_target_warnings(gyro_firmware_core)

# --- the exported sketch folder (Arduino IDE / arduino-cli) ---------------------
add_custom_target(gyro_firmware_sketch ALL
  COMMAND "${CMAKE_COMMAND}"
          -DSKETCH_DIR=${GYRO_FIRMWARE_SKETCH_SRC}
          -DGYRO_INCLUDE=${PROJECT_SOURCE_DIR}/libgyro/include/gyro
          -DOUT=${GYRO_FIRMWARE_SKETCH_DIR}
          -P "${GYRO_FIRMWARE_DIR}/cmake/export-sketch.cmake"
  COMMENT "Exporting the Arduino sketch folder to ${GYRO_FIRMWARE_SKETCH_DIR}"
  VERBATIM)

# --- the AVR image ---------------------------------------------------------------
set(GYRO_FIRMWARE_FOUND OFF)
if(GYRO_BUILD_FIRMWARE)
  find_program(GYRO_AVR_GCC avr-gcc)
  find_program(GYRO_AVR_SIZE avr-size)
  set(GYRO_ARDUINO_AVR "/usr/share/arduino/hardware/arduino/avr" CACHE PATH
      "Arduino AVR platform (Debian's arduino-core-avr)")
  if(GYRO_AVR_GCC AND GYRO_AVR_SIZE AND EXISTS "${GYRO_ARDUINO_AVR}/cores/arduino/Arduino.h")
    include(ExternalProject)
    set(GYRO_FIRMWARE_BINARY_DIR "${CMAKE_BINARY_DIR}/firmware/avr")
    set(GYRO_FIRMWARE_ELF "${GYRO_FIRMWARE_BINARY_DIR}/gyro_drift.elf")
    set(GYRO_FIRMWARE_HEX "${GYRO_FIRMWARE_BINARY_DIR}/gyro_drift.hex")
    set(GYRO_FIRMWARE_TARGET gyro_firmware_avr)
    ExternalProject_Add(gyro_firmware_avr
      SOURCE_DIR "${GYRO_FIRMWARE_DIR}"
      BINARY_DIR "${GYRO_FIRMWARE_BINARY_DIR}"
      PREFIX "${CMAKE_BINARY_DIR}/firmware/avr-ep"
      CMAKE_ARGS
        -DCMAKE_TOOLCHAIN_FILE=${GYRO_FIRMWARE_DIR}/cmake/avr-toolchain.cmake
        -DCMAKE_BUILD_TYPE=MinSizeRel
        -DGYRO_SKETCH_DIR=${GYRO_FIRMWARE_SKETCH_DIR}
        -DGYRO_ARDUINO_AVR=${GYRO_ARDUINO_AVR}
      BUILD_COMMAND "${CMAKE_COMMAND}" --build <BINARY_DIR> --parallel 2
      INSTALL_COMMAND ""
      BUILD_ALWAYS ON
      BUILD_BYPRODUCTS "${GYRO_FIRMWARE_ELF}" "${GYRO_FIRMWARE_HEX}"
      DEPENDS gyro_firmware_sketch)
    set(GYRO_FIRMWARE_FOUND ON)
    message(STATUS "gyro firmware: AVR image ${GYRO_FIRMWARE_ELF}")
  else()
    message(STATUS "gyro firmware: avr-gcc, avr-size or the Arduino core (${GYRO_ARDUINO_AVR}) "
                   "not found, the AVR image is not built (scripts/install-deps.sh installs them)")
  endif()
endif()

if(GYRO_BUILD_TESTS AND GYRO_FIRMWARE_FOUND)
  add_test(NAME firmware_size
    COMMAND "${CMAKE_COMMAND}" -DELF=${GYRO_FIRMWARE_ELF} -DAVR_SIZE=${GYRO_AVR_SIZE}
            -DFLASH_LIMIT=30720 -DRAM_LIMIT=1536
            -P "${GYRO_FIRMWARE_DIR}/cmake/check-size.cmake")
  set_tests_properties(firmware_size PROPERTIES LABELS "firmware")
  # The exported sketch compiles with the Arduino IDE's own builder (Debian's
  # arduino-builder, in scripts/install-deps.sh); skipped without it.
  find_program(GYRO_ARDUINO_BUILDER arduino-builder)
  if(GYRO_ARDUINO_BUILDER)
    # .../hardware/arduino/avr -> .../hardware
    get_filename_component(GYRO_ARDUINO_HARDWARE "${GYRO_ARDUINO_AVR}/../.." ABSOLUTE)
    add_test(NAME firmware_arduino_ide
      COMMAND "${CMAKE_COMMAND}" -DARDUINO_BUILDER=${GYRO_ARDUINO_BUILDER}
              -DHARDWARE_DIR=${GYRO_ARDUINO_HARDWARE}
              -DSKETCH=${GYRO_FIRMWARE_SKETCH_DIR}/gyro_drift.ino
              -DBUILD_PATH=${CMAKE_BINARY_DIR}/firmware/arduino-builder
              -P "${GYRO_FIRMWARE_DIR}/cmake/arduino-builder-check.cmake")
    set_tests_properties(firmware_arduino_ide PROPERTIES LABELS "firmware" TIMEOUT 300)
  else()
    message(STATUS "gyro firmware: arduino-builder not found, the Arduino IDE check is skipped")
  endif()
endif()
