# export-sketch.cmake: writes a self-contained Arduino sketch folder (what the
# Arduino IDE / arduino-cli open) from the sources in git:
#   <OUT>/gyro_drift.ino, <OUT>/src/*     copied from firmware/gyro_drift/
#   <OUT>/src/gyro/<shared header>        copied from libgyro/include/gyro/
# The shared headers (the wire protocol, the MPU6050 register map, the yaw
# integrator) are
# included as "gyro/wire.h" with quotes, which the compiler finds next to the
# including file in the export and through -I libgyro/include in the host
# build, so each lives once in git.
# Usage: cmake -DSKETCH_DIR=... -DGYRO_INCLUDE=<libgyro/include/gyro> -DOUT=...
#        -P export-sketch.cmake
# Files are copied only when changed (timestamps kept), so incremental AVR
# builds stay incremental; files no longer in the source are removed.
cmake_minimum_required(VERSION 3.25)
foreach(var SKETCH_DIR GYRO_INCLUDE OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "export-sketch.cmake: -D${var}=... is required")
  endif()
endforeach()

file(GLOB_RECURSE sources RELATIVE "${SKETCH_DIR}" "${SKETCH_DIR}/*")
set(shared_headers wire.h mpu6050_registers.h yaw_integrator.h)
set(wanted "")
foreach(header ${shared_headers})
  list(APPEND wanted "src/gyro/${header}")
endforeach()
foreach(rel ${sources})
  list(APPEND wanted "${rel}")
  get_filename_component(dir "${OUT}/${rel}" DIRECTORY)
  file(COPY "${SKETCH_DIR}/${rel}" DESTINATION "${dir}")
endforeach()
foreach(header ${shared_headers})
  file(COPY "${GYRO_INCLUDE}/${header}" DESTINATION "${OUT}/src/gyro")
endforeach()

file(GLOB_RECURSE present RELATIVE "${OUT}" "${OUT}/*")
foreach(rel ${present})
  if(NOT rel IN_LIST wanted)
    file(REMOVE "${OUT}/${rel}")
  endif()
endforeach()
