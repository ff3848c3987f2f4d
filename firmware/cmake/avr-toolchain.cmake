# avr-toolchain.cmake: cross-compiling for the ATmega328P (Arduino Nano) with
# Debian's avr-gcc (gcc-avr, binutils-avr, avr-libc). Used by firmware/'s
# AVR-only CMake project:
#   cmake -S firmware -B build/avr -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/avr-toolchain.cmake
# The MCU flags are set by that project (GYRO_AVR_MCU, default atmega328p).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR avr)

find_program(AVR_GCC avr-gcc REQUIRED)
find_program(AVR_GXX avr-g++ REQUIRED)
find_program(AVR_OBJCOPY avr-objcopy REQUIRED)
find_program(AVR_SIZE avr-size REQUIRED)

set(CMAKE_C_COMPILER "${AVR_GCC}")
set(CMAKE_CXX_COMPILER "${AVR_GXX}")
set(CMAKE_ASM_COMPILER "${AVR_GCC}")
set(CMAKE_OBJCOPY "${AVR_OBJCOPY}" CACHE FILEPATH "avr-objcopy")
set(CMAKE_SIZE "${AVR_SIZE}" CACHE FILEPATH "avr-size")

# No host libraries or programs: a try_compile cannot link without an -mmcu.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_EXECUTABLE_SUFFIX_C ".elf")
set(CMAKE_EXECUTABLE_SUFFIX_CXX ".elf")
