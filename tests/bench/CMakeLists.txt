find_package(benchmark REQUIRED)

# kerf-bench: every Google Benchmark of the project in one program.
add_executable(kerf-bench geometry_bench.cpp shear_cell_bench.cpp)
target_link_libraries(kerf-bench PRIVATE kerf_engine benchmark::benchmark benchmark::benchmark_main)
