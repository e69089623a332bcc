find_package(benchmark REQUIRED)

# kerf-bench: every Google Benchmark of the project in one program.
add_executable(kerf-bench geometry_bench.cpp shear_cell_bench.cpp reference_scene_bench.cpp
                          dense_squares_bench.cpp)
target_link_libraries(kerf-bench PRIVATE kerf_engine kerf_cases kerf_spec benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(kerf-bench PRIVATE KERF_SCENES_DIR="${PROJECT_SOURCE_DIR}/engine/scenes")

# The dense packing as a LAMMPS data file, for peer_lammps.sh.
add_executable(kerf-dense-squares-data dense_squares_lammps_data.cpp)
target_link_libraries(kerf-dense-squares-data PRIVATE kerf_cases)

# The peer benchmark's smoke run: LAMMPS and kerf on the 32-square stack, both still jammed.
add_test(NAME bench.peer_lammps_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/peer_lammps.sh --smoke --build ${CMAKE_BINARY_DIR})
set_tests_properties(bench.peer_lammps_smoke PROPERTIES TIMEOUT 120)

# Smoke runs of the two benchmark programs: every Google Benchmark once, briefly, and the
# service benchmark at its tiny size. They show that each runs and prints its counters; no
# timing is asserted (speed is measured by hand, on a quiet machine).
add_test(NAME bench.kerf_bench_smoke
         COMMAND bash -c "set -o pipefail; \"$0\" --benchmark_min_time=0.001 | tee /dev/stderr | grep body_steps_per_second > /dev/null"
                 $<TARGET_FILE:kerf-bench>)
set_tests_properties(bench.kerf_bench_smoke PROPERTIES TIMEOUT 300)
# The load test in miniature (4 clients, 3 s, one remote worker): it runs and loses nothing.
add_test(NAME bench.load_test_smoke
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/load_test.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --smoke)
set_tests_properties(bench.load_test_smoke PROPERTIES TIMEOUT 300
  ENVIRONMENT "KERF_PROTO_PYTHON=${CMAKE_BINARY_DIR}/python")
add_test(NAME bench.service_bench_smoke
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/service_bench.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --smoke)
set_tests_properties(bench.service_bench_smoke PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "\"per_watcher_kib\"")
