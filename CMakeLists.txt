# kerf: one build for everything (engine, server, clients, tests, benchmarks).
# C is enabled because CMake's FindHDF5 needs it (used by the engine's io module).
cmake_minimum_required(VERSION 3.25)
project(kerf VERSION 0.1.0 DESCRIPTION "DEM simulation service for slurry wire sawing"
        LANGUAGES C CXX)

option(KERF_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(KERF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KERF_BUILD_TESTS "Build the unit and integration tests" ON)
option(KERF_BUILD_BENCH "Build kerf-bench (Google Benchmark)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Warnings and floating-point rules for every kerf target.
# -ffp-contract=off: no fused multiply-add contraction, so Release, Debug and sanitizer
# builds round identically and results stay bit-identical across build types.
add_library(kerf_options INTERFACE)
target_compile_options(kerf_options INTERFACE -Wall -Wextra -Wshadow -ffp-contract=off
                       $<$<BOOL:${KERF_WERROR}>:-Werror>)
if(KERF_SANITIZE)
  target_compile_options(kerf_options INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(kerf_options INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(proto)
add_subdirectory(engine)
add_subdirectory(server)
add_subdirectory(clients)

if(KERF_BUILD_TESTS OR KERF_BUILD_BENCH)
  enable_testing()
  add_subdirectory(tests)
endif()
