find_package(benchmark REQUIRED)

# kerf-bench: every Google Benchmark of the project in one program.
add_executable(kerf-bench geometry_bench.cpp shear_cell_bench.cpp reference_scene_bench.cpp)
target_link_libraries(kerf-bench PRIVATE kerf_engine kerf_scene_spec benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(kerf-bench PRIVATE KERF_SCENES_DIR="${PROJECT_SOURCE_DIR}/engine/scenes")
