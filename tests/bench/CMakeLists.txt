find_package(benchmark REQUIRED)

# kerf-bench: every Google Benchmark of the project in one program.
add_executable(kerf-bench geometry_bench.cpp shear_cell_bench.cpp reference_scene_bench.cpp
                          dense_squares_bench.cpp)
target_link_libraries(kerf-bench PRIVATE kerf_engine kerf_scene_spec benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(kerf-bench PRIVATE KERF_SCENES_DIR="${PROJECT_SOURCE_DIR}/engine/scenes")

# The dense packing as a LAMMPS data file, for peer_lammps.sh.
add_executable(kerf-dense-squares-data dense_squares_lammps_data.cpp)
target_link_libraries(kerf-dense-squares-data PRIVATE kerf_engine)

# The peer benchmark's smoke run: LAMMPS and kerf on the 32-square stack, both still jammed.
add_test(NAME bench.peer_lammps_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/peer_lammps.sh --smoke --build ${CMAKE_BINARY_DIR})
set_tests_properties(bench.peer_lammps_smoke PROPERTIES TIMEOUT 120)
