cmake_minimum_required(VERSION 3.20)
project(ecodrive VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(ECODRIVE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ECODRIVE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ECODRIVE_BUILD_PYTHON "Build the Python package ecodrive (pybind11) into build/python" ON)

include(${CMAKE_CURRENT_SOURCE_DIR}/third_party.cmake)

# Warnings for our own code only; third-party headers are included as SYSTEM.
add_library(ecodrive_warnings INTERFACE)
target_compile_options(ecodrive_warnings INTERFACE -Wall -Wextra -Wpedantic)

# Every library includes from the repository root: #include "lib/world/idm.h".
set(ECODRIVE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(lib/core)
add_subdirectory(lib/distributed)
add_subdirectory(lib/config)
add_subdirectory(lib/world)
add_subdirectory(lib/geometry)
add_subdirectory(lib/safety)
add_subdirectory(lib/rl)
add_subdirectory(lib/experiment)
add_subdirectory(app)

if(ECODRIVE_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(ECODRIVE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(ECODRIVE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
