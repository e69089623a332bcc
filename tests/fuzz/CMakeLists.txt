# libFuzzer targets (KERF_FUZZ, the fuzz preset): one program per input kerf takes from
# outside, each built against the instrumented libraries and linked with libFuzzer's main.
# `cmake --build build/fuzz --target kerf_fuzzers` builds them (and the seed writer) and only
# what they need; tests/fuzz/run.sh runs them on a copy of corpus/.
add_custom_target(kerf_fuzzers)

function(kerf_fuzzer name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE kerf_options)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(kerf_fuzzers ${name})
endfunction()

# The world the checkpoint fuzzers restore into, and the seed writer's run.
add_library(kerf_fuzz_world STATIC fuzz_world.cpp)
target_link_libraries(kerf_fuzz_world PUBLIC kerf_spec kerf_engine_internals PRIVATE kerf_options)

kerf_fuzzer(fuzz_scene)
target_link_libraries(fuzz_scene PRIVATE kerf_spec kerf_engine_internals)

kerf_fuzzer(fuzz_checkpoint)
target_link_libraries(fuzz_checkpoint PRIVATE kerf_fuzz_world)

kerf_fuzzer(fuzz_run_checkpoint)
target_link_libraries(fuzz_run_checkpoint PRIVATE kerf_fuzz_world kerf_run)

# HDF5's API too: the fuzzer edits a real record through it (fuzz_run_record.cpp says why).
find_package(HDF5 REQUIRED COMPONENTS C CXX)
kerf_fuzzer(fuzz_run_record)
target_link_libraries(fuzz_run_record PRIVATE kerf_io HDF5::HDF5)

# The request parser alone: kerf_http carries the whole service (gRPC, the store, TLS), which
# the parser does not use and a fuzz build need not compile.
kerf_fuzzer(fuzz_http_request ${PROJECT_SOURCE_DIR}/server/http/http_request.cpp)
target_include_directories(fuzz_http_request PRIVATE ${PROJECT_SOURCE_DIR}/server)

kerf_fuzzer(fuzz_page_token)
target_link_libraries(fuzz_page_token PRIVATE kerf_store)

add_executable(kerf-fuzz-seeds make_seeds.cpp)
target_link_libraries(kerf-fuzz-seeds PRIVATE kerf_fuzz_world kerf_run kerf_store kerf_options)
add_dependencies(kerf_fuzzers kerf-fuzz-seeds)
