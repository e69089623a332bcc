include(GoogleTest)

# One test program per engine concern; ctest sees every test case by name.
function(kerf_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE kerf_engine kerf_cases GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST)
endfunction()

kerf_unit_test(test_geometry
  geometry/polygon_properties_test.cpp
  geometry/polygon_validation_test.cpp
  geometry/overlap_closed_form_test.cpp
  geometry/overlap_invariance_test.cpp
  geometry/overlap_degenerate_test.cpp
  geometry/overlap_property_test.cpp
  geometry/convex_clip_test.cpp
  geometry/separation_memory_test.cpp
  geometry/face_lanes_test.cpp
)
kerf_unit_test(test_util
  util/fnv1a_test.cpp
)
kerf_unit_test(test_contact
  contact/pair_parameters_test.cpp
  contact/contact_law_test.cpp
  contact/material_test.cpp
  contact/restitution_test.cpp
  contact/surface_law_test.cpp
)
kerf_unit_test(test_integrate
  integrate/integrator_test.cpp
  integrate/convergence_test.cpp
  integrate/checkpoint_test.cpp
  integrate/dof_ranges_test.cpp
)
kerf_unit_test(test_world
  world/broad_phase_test.cpp
  world/checkpoint_test.cpp
  world/checkpoint_bounds_test.cpp
  world/corner_impact_test.cpp
  world/dense_squares_test.cpp
  world/determinism_test.cpp
  world/ledger_terms_test.cpp
  world/flat_impact_test.cpp
  world/impact_closed_form_test.cpp
  world/grain_events_test.cpp
  world/fracture_run_test.cpp
  world/gas_energy_test.cpp
  world/oblique_impact_test.cpp
  world/pair_outcomes_test.cpp
  world/periodic_seam_test.cpp
  world/step_threads_test.cpp
  world/stress_test.cpp
  world/time_step_test.cpp
)
kerf_unit_test(test_spec
  spec/spec_test.cpp
  spec/parameters_test.cpp
  spec/text_choices_test.cpp
)
target_link_libraries(test_spec PRIVATE kerf_spec)
target_compile_definitions(test_spec PRIVATE KERF_SCENES_DIR="${PROJECT_SOURCE_DIR}/engine/scenes")
# docs/scenes.md is kerf-scene-table's output: the table cannot drift from scene.proto.
add_test(NAME spec.scenes_doc_is_current
         COMMAND ${CMAKE_COMMAND} -DTABLE_TOOL=$<TARGET_FILE:kerf-scene-table>
                 -DMODEL=${PROJECT_SOURCE_DIR}/docs/model.md -DDOC=${PROJECT_SOURCE_DIR}/docs/scenes.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/spec/scenes_doc_is_current.cmake)
kerf_unit_test(test_scene
  scene/standard_normal_test.cpp
  scene/grit_fit_test.cpp
  scene/size_sampler_test.cpp
  scene/voronoi_test.cpp
  scene/grain_shapes_test.cpp
  scene/scene_input_errors_test.cpp
)
kerf_unit_test(test_fluid
  fluid/fluid_forces_test.cpp
  fluid/spin_test.cpp
  fluid/couette_drift_test.cpp
  fluid/schiller_naumann_test.cpp
)
kerf_unit_test(test_fracture
  fracture/indentation_test.cpp
  fracture/event_rule_test.cpp
  fracture/grain_event_rule_test.cpp
  fracture/fragment_test.cpp
  fracture/surface_cut_test.cpp
  fracture/surface_cut_random_test.cpp
)
kerf_unit_test(test_measure
  measure/removal_rate_test.cpp
  measure/removal_rate_coverage_test.cpp
  measure/student_t_test.cpp
  measure/event_log_rate_test.cpp
  measure/roughness_test.cpp
  measure/preston_test.cpp
  measure/depth_statistics_test.cpp
  measure/surface_after_cut_test.cpp
  measure/warmup_test.cpp
)
# Run records (engine/io): the test reads its file back with HDF5's C++ API, and, when Debian's
# /usr/bin/python3 has h5py (python3-h5py), a second test reads one with h5py: the fixture
# runs the C++ test once more, keeping its file for the Python one.
kerf_unit_test(test_io
  io/run_record_test.cpp
  io/crafted_record_test.cpp
)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
target_link_libraries(test_io PRIVATE kerf_io HDF5::HDF5)
find_program(KERF_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(KERF_PYTHON3)
  execute_process(COMMAND ${KERF_PYTHON3} -c "import h5py" RESULT_VARIABLE kerf_h5py_status
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(KERF_PYTHON3 AND kerf_h5py_status EQUAL 0)
  set(kerf_io_record ${CMAKE_CURRENT_BINARY_DIR}/run_record_for_h5py.h5)
  add_test(NAME io.write_record_for_h5py
           COMMAND test_io --gtest_filter=RunRecord.KnownRecordReadsBackExactly)
  set_tests_properties(io.write_record_for_h5py PROPERTIES
                       ENVIRONMENT KERF_RUN_RECORD_OUT=${kerf_io_record} FIXTURES_SETUP kerf_io_record)
  add_test(NAME io.h5py_reads_record
           COMMAND ${KERF_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/io/read_run_record.py ${kerf_io_record})
  set_tests_properties(io.h5py_reads_record PROPERTIES FIXTURES_REQUIRED kerf_io_record)
else()
  message(STATUS "kerf: no h5py for /usr/bin/python3, the h5py run-record test is left out")
endif()
# The server's store (server/store): SHA-256, the result-cache key, the SQLite queue and results.
# The test opens the database itself too (a second connection), hence SQLite here.
kerf_unit_test(test_access access/access_test.cpp)
target_link_libraries(test_access PRIVATE kerf_access)
kerf_unit_test(test_store store/sha256_test.cpp store/cache_key_test.cpp store/store_test.cpp)
find_package(SQLite3 REQUIRED)
target_link_libraries(test_store PRIVATE kerf_store SQLite::SQLite3)
target_compile_definitions(test_store PRIVATE KERF_SCENES_DIR="${PROJECT_SOURCE_DIR}/engine/scenes")
# The run loop's own files (engine/run).
kerf_unit_test(test_run run/checkpoint_file_test.cpp run/resumed_record_test.cpp run/reference_scene_test.cpp
  run/run_checkpoint_test.cpp)
target_link_libraries(test_run PRIVATE kerf_run)
target_compile_definitions(test_run PRIVATE KERF_SCENES_DIR="${PROJECT_SOURCE_DIR}/engine/scenes")
# kerf's one JSON spelling of the messages (proto/kerf/json).
kerf_unit_test(test_json json/message_json_test.cpp)
target_link_libraries(test_json PRIVATE kerf_proto_json kerf_service_proto)
# The server's job manager and watch feeds, without a network.
kerf_unit_test(test_service service/job_feed_test.cpp service/job_journal_test.cpp service/job_manager_test.cpp
  service/random_id_test.cpp service/record_archive_test.cpp service/worker_lease_test.cpp)
target_link_libraries(test_service PRIVATE kerf_service)
target_compile_definitions(test_service PRIVATE KERF_SCENES_DIR="${PROJECT_SOURCE_DIR}/engine/scenes")
# The HTTP gateway's parser and server, over loopback sockets; the TLS tests make their
# certificates and connect with OpenSSL.
find_package(OpenSSL REQUIRED COMPONENTS SSL)
kerf_unit_test(test_http http/http_request_test.cpp http/http_server_test.cpp http/http_server_tls_test.cpp
  http/time_series_json_test.cpp)
target_link_libraries(test_http PRIVATE kerf_http OpenSSL::SSL)
# The kerf CLI's pure parts (clients/cpp): options, values, JSON, CSV, tables, exit codes,
# progress lines, scene files, downloads. No server is needed.
kerf_unit_test(test_client
  client/options_test.cpp
  client/option_values_test.cpp
  client/output_csv_test.cpp
  client/output_json_test.cpp
  client/exit_codes_test.cpp
  client/progress_bar_test.cpp
  client/files_test.cpp
)
target_link_libraries(test_client PRIVATE kerf_client)
