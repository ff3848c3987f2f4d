# A tiny project that uses the INSTALLED libgyro package, as a user would:
# find_package(libgyro CONFIG REQUIRED) and link gyro::gyro.
cmake_minimum_required(VERSION 3.25)
project(gyro-consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(libgyro 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gyro::gyro)
