# kerf: one build for everything (engine, server, clients, tests, benchmarks).
# C is enabled because CMake's FindHDF5 needs it (used by the engine's io module).
cmake_minimum_required(VERSION 3.25)
project(kerf VERSION 0.1.0 DESCRIPTION "DEM simulation service for slurry wire sawing"
        LANGUAGES C CXX)

option(KERF_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(KERF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KERF_BUILD_TESTS "Build the unit and integration tests" ON)
option(KERF_BUILD_BENCH "Build kerf-bench (Google Benchmark)" ON)
option(KERF_FUZZ "Build the libFuzzer targets (tests/fuzz, clang only), with kerf's libraries instrumented" OFF)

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
# Coverage feedback for libFuzzer in every kerf library, beside the sanitizers that turn a
# silent memory error into a crash the fuzzer reports. fuzzer-no-link: only the fuzz targets
# link libFuzzer's main (tests/fuzz); any other program of the build links as with KERF_SANITIZE.
if(KERF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KERF_FUZZ needs clang (libFuzzer): configure with the fuzz preset")
  endif()
  target_compile_options(kerf_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(kerf_options INTERFACE -fsanitize=address,undefined)
endif()

# Every JSON kerf writes but the canonical scene text (whose spelling is the cache key's
# contract, spec/canonical_json.h): results, the stress report, the gateway, the CLI.
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
# The command lines of kerf-server, kerf-worker and kerf-sim: one dialect (`--x v`, `--x=v`),
# --help everywhere.
find_package(CLI11 2.1 CONFIG REQUIRED)

add_subdirectory(proto)
add_subdirectory(engine)
add_subdirectory(server)
add_subdirectory(clients)

# Installing (cmake --install BUILD --prefix /usr/local): the four programs, the scenes, the
# Python package with its generated messages, the systemd units and the manual. The Python
# package goes where Debian's /usr/bin/python3 looks under the prefix
# (lib/python3.11/dist-packages), so that `python3 -m kerf` works without PYTHONPATH.
include(GNUInstallDirs)
install(TARGETS kerf-sim kerf-server kerf-worker kerf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY engine/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/kerf/scenes FILES_MATCHING PATTERN "*.json")
install(FILES deploy/kerf-server.service deploy/kerf-server.default deploy/kerf-worker.service deploy/kerf-worker.default
        DESTINATION ${CMAKE_INSTALL_DATADIR}/kerf/deploy)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md")
# Debian's interpreter, the one with python3-grpcio (not whatever python3 is first on PATH).
set(KERF_PYTHON_VERSION 3.11)
if(EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import sys; print('%d.%d' % sys.version_info[:2])"
                  OUTPUT_VARIABLE KERF_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
set(KERF_INSTALL_PYTHONDIR lib/python${KERF_PYTHON_VERSION}/dist-packages CACHE STRING
    "Where the kerf Python package is installed, under the prefix")
install(DIRECTORY clients/python/kerf DESTINATION ${KERF_INSTALL_PYTHONDIR} PATTERN "__pycache__" EXCLUDE)
# kerf-sim's plots: the package under its own prefix once installed; in this build tree, the
# checkout's (a file beside the programs, not installed, so an installed kerf-sim never looks
# into a source tree).
target_compile_definitions(kerf-sim PRIVATE KERF_INSTALL_PYTHONDIR="${KERF_INSTALL_PYTHONDIR}")
file(WRITE ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/kerf-python-path "${PROJECT_SOURCE_DIR}/clients/python\n")
install(DIRECTORY ${CMAKE_BINARY_DIR}/python/kerf/v1 DESTINATION ${KERF_INSTALL_PYTHONDIR}/kerf)

if(KERF_BUILD_TESTS OR KERF_BUILD_BENCH)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KERF_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
