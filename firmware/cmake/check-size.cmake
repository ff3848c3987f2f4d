# check-size.cmake: the firmware size check run by ctest (firmware_size).
# Fails when the ELF is missing, when flash (.text + .data) exceeds
# FLASH_LIMIT bytes, or when static RAM (.data + .bss) exceeds RAM_LIMIT
# bytes (the rest of the 2048 bytes is the stack's). Prints the sizes.
# Usage: cmake -DELF=... -DAVR_SIZE=... -DFLASH_LIMIT=30720 -DRAM_LIMIT=1536 -P check-size.cmake
cmake_minimum_required(VERSION 3.25)
if(NOT EXISTS "${ELF}")
  message(FATAL_ERROR "firmware ELF not found: ${ELF} (did the AVR build fail?)")
endif()
execute_process(COMMAND "${AVR_SIZE}" -A "${ELF}"
  OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${AVR_SIZE} failed on ${ELF}: ${rc}")
endif()
foreach(section text data bss)
  set(${section} 0)
  if(out MATCHES "\n\\.${section}[ \t]+([0-9]+)")
    set(${section} ${CMAKE_MATCH_1})
  endif()
endforeach()
math(EXPR flash "${text} + ${data}")
math(EXPR ram "${data} + ${bss}")
message("firmware size: flash ${flash} / ${FLASH_LIMIT} bytes (.text ${text} + .data ${data}), "
        "static RAM ${ram} / ${RAM_LIMIT} bytes (.data ${data} + .bss ${bss})")
if(flash GREATER FLASH_LIMIT)
  message(FATAL_ERROR "flash use ${flash} exceeds ${FLASH_LIMIT} bytes")
endif()
if(ram GREATER RAM_LIMIT)
  message(FATAL_ERROR "static RAM ${ram} exceeds ${RAM_LIMIT} bytes")
endif()
