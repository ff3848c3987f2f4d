# The AVR firmware image: an AVR-only CMake project (toolchain
# cmake/avr-toolchain.cmake) that compiles the Arduino sketch the way the
# Arduino IDE does, without the IDE and without Java:
#   - Debian's Arduino core (arduino-core-avr) and its Wire library, variant
#     eightanaloginputs (the Nano), -mmcu=atmega328p -DF_CPU=16000000L
#     -DARDUINO=10819 -DARDUINO_AVR_NANO -DARDUINO_ARCH_AVR;
#     -DDECIMAL_DIG=__DECIMAL_DIG__ because Debian's core does not compile
#     with Debian's avr-gcc otherwise (docs/firmware.md, "Building");
#   - the sketch from an exported, self-contained sketch folder
#     (GYRO_SKETCH_DIR: gyro_drift.ino + src/, with src/gyro/wire.h and
#     src/gyro/mpu6050_registers.h and src/gyro/yaw_integrator.h), i.e.
#     exactly what the IDE would compile: the .ino becomes a .cpp that starts
#     with #include <Arduino.h>, and src/ is compiled recursively.
# Outputs gyro_drift.elf and gyro_drift.hex in the binary directory.
#
# The top-level project builds this as an ExternalProject (firmware.cmake).
# Standalone:
#   cmake -S firmware -B build/avr -G Ninja \
#     -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/avr-toolchain.cmake
#   cmake --build build/avr
# (without GYRO_SKETCH_DIR the sketch is exported at configure time.)
cmake_minimum_required(VERSION 3.25)
project(gyro_drift_firmware LANGUAGES C CXX ASM)

if(NOT CMAKE_SYSTEM_PROCESSOR STREQUAL "avr")
  message(FATAL_ERROR "firmware/ is the AVR image: configure it with "
                      "-DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/avr-toolchain.cmake")
endif()

set(GYRO_ARDUINO_AVR "/usr/share/arduino/hardware/arduino/avr" CACHE PATH
    "Arduino AVR platform (Debian's arduino-core-avr)")
set(GYRO_AVR_MCU "atmega328p" CACHE STRING "-mmcu")
set(GYRO_AVR_F_CPU "16000000L" CACHE STRING "F_CPU")
set(GYRO_ARDUINO_VARIANT "eightanaloginputs" CACHE STRING "Arduino variant (Nano)")
set(GYRO_SKETCH_NAME "gyro_drift")

if(NOT EXISTS "${GYRO_ARDUINO_AVR}/cores/arduino/Arduino.h")
  message(FATAL_ERROR "Arduino core not found in ${GYRO_ARDUINO_AVR} (apt-get install arduino-core-avr)")
endif()

if(NOT GYRO_SKETCH_DIR)
  set(GYRO_SKETCH_DIR "${CMAKE_CURRENT_BINARY_DIR}/sketch/${GYRO_SKETCH_NAME}")
  execute_process(COMMAND "${CMAKE_COMMAND}"
    -DSKETCH_DIR=${CMAKE_CURRENT_SOURCE_DIR}/${GYRO_SKETCH_NAME}
    -DGYRO_INCLUDE=${CMAKE_CURRENT_SOURCE_DIR}/../libgyro/include/gyro
    -DOUT=${GYRO_SKETCH_DIR}
    -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/export-sketch.cmake"
    COMMAND_ERROR_IS_FATAL ANY)
endif()

set(core_dir "${GYRO_ARDUINO_AVR}/cores/arduino")
set(wire_dir "${GYRO_ARDUINO_AVR}/libraries/Wire/src")
set(variant_dir "${GYRO_ARDUINO_AVR}/variants/${GYRO_ARDUINO_VARIANT}")

# The flags of Debian's platform.txt (minus -flto, which Debian's avr-gcc 5.4
# handles poorly without the plugin-aware ar), for every source.
set(mcu_flags -mmcu=${GYRO_AVR_MCU})
set(defs F_CPU=${GYRO_AVR_F_CPU} ARDUINO=10819 ARDUINO_AVR_NANO ARDUINO_ARCH_AVR
         DECIMAL_DIG=__DECIMAL_DIG__)
set(common_flags ${mcu_flags} -Os -g -ffunction-sections -fdata-sections)
set(cxx_flags -std=gnu++11 -fpermissive -fno-exceptions -fno-threadsafe-statics
              -Wno-error=narrowing)
set(c_flags -std=gnu11)

# --- the Arduino core and Wire (third-party: their warnings are not ours) -----
file(GLOB core_sources "${core_dir}/*.c" "${core_dir}/*.cpp" "${core_dir}/*.S")
add_library(arduino_core STATIC ${core_sources}
  "${wire_dir}/Wire.cpp" "${wire_dir}/utility/twi.c")
target_include_directories(arduino_core PUBLIC "${core_dir}" "${variant_dir}" "${wire_dir}")
target_compile_definitions(arduino_core PUBLIC ${defs})
target_compile_options(arduino_core PUBLIC ${common_flags}
  $<$<COMPILE_LANGUAGE:CXX>:${cxx_flags}>
  $<$<COMPILE_LANGUAGE:C>:${c_flags}>
  $<$<COMPILE_LANGUAGE:ASM>:-x assembler-with-cpp>)
target_compile_options(arduino_core PRIVATE -w)

# --- the sketch, from the exported folder -------------------------------------
set(ino "${GYRO_SKETCH_DIR}/${GYRO_SKETCH_NAME}.ino")
set(ino_cpp "${CMAKE_CURRENT_BINARY_DIR}/${GYRO_SKETCH_NAME}.ino.cpp")
set(ino_script "${CMAKE_CURRENT_BINARY_DIR}/ino-to-cpp.cmake")
file(WRITE "${ino_script}" [=[
# What the Arduino builder does to a .ino whose functions are all declared
# before use: prepend <Arduino.h> and keep the line numbers.
file(READ "${INO}" body)
file(WRITE "${OUT}.tmp" "#include <Arduino.h>\n#line 1 \"${INO}\"\n${body}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
]=])
add_custom_command(OUTPUT "${ino_cpp}"
  COMMAND "${CMAKE_COMMAND}" -DINO=${ino} -DOUT=${ino_cpp} -P "${ino_script}"
  DEPENDS "${ino}" "${ino_script}"
  COMMENT "Arduino preprocessing of ${GYRO_SKETCH_NAME}.ino")
file(GLOB_RECURSE sketch_sources CONFIGURE_DEPENDS
  "${GYRO_SKETCH_DIR}/src/*.cpp" "${GYRO_SKETCH_DIR}/src/*.c")

add_executable(${GYRO_SKETCH_NAME} "${ino_cpp}" ${sketch_sources})
target_include_directories(${GYRO_SKETCH_NAME} PRIVATE "${GYRO_SKETCH_DIR}")
target_link_libraries(${GYRO_SKETCH_NAME} PRIVATE arduino_core)
# Our own code: warnings are errors here too (the host build adds
# -Wconversion and friends on the same sources).
target_compile_options(${GYRO_SKETCH_NAME} PRIVATE -Wall -Wextra -Werror)
target_link_options(${GYRO_SKETCH_NAME} PRIVATE ${mcu_flags} -Os -Wl,--gc-sections)
target_link_libraries(${GYRO_SKETCH_NAME} PRIVATE m)

set(elf "${CMAKE_CURRENT_BINARY_DIR}/${GYRO_SKETCH_NAME}.elf")
set(hex "${CMAKE_CURRENT_BINARY_DIR}/${GYRO_SKETCH_NAME}.hex")
set_target_properties(${GYRO_SKETCH_NAME} PROPERTIES
  OUTPUT_NAME ${GYRO_SKETCH_NAME} SUFFIX ".elf"
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
add_custom_command(TARGET ${GYRO_SKETCH_NAME} POST_BUILD
  COMMAND "${CMAKE_OBJCOPY}" -O ihex -R .eeprom "${elf}" "${hex}"
  COMMAND "${CMAKE_SIZE}" -A "${elf}"
  BYPRODUCTS "${hex}"
  COMMENT "gyro_drift.hex")
