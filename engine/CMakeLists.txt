# The engine: a library with no dependency on the service (no gRPC, no SQLite), and kerf-sim.

# kerf's one table of Student's t quantiles, shared with kerf.fit and the dashboard, compiled in.
set(kerf_student_t_json ${PROJECT_SOURCE_DIR}/clients/python/kerf/student_t_975.json)
set(kerf_student_t_table ${CMAKE_CURRENT_BINARY_DIR}/generated/kerf/student_t_975_table.h)
add_custom_command(
  OUTPUT ${kerf_student_t_table}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${kerf_student_t_json} -DOUTPUT=${kerf_student_t_table}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/measure/embed_student_t.cmake
  DEPENDS ${kerf_student_t_json} ${CMAKE_CURRENT_SOURCE_DIR}/measure/embed_student_t.cmake
  COMMENT "Compiling in the Student t table")

# Two faces. include/kerf/ is what the server and the clients may use: the run, the scene
# message's reading and canonical text, the run record, the value types they carry. The rest
# (world/, contact/, physics/, ...) is the engine's own, seen by its libraries, kerf-sim, the
# validation cases, the tests and the benchmarks through kerf_engine_internals, so that a reach
# into world/ from server/ does not compile.
add_library(kerf_engine_internals INTERFACE)
target_include_directories(kerf_engine_internals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_library(kerf_engine STATIC
  geometry/polygon.cpp
  geometry/convex_clip.cpp
  geometry/sutherland_hodgman.cpp
  geometry/separating_axis.cpp
  geometry/face_lanes.cpp
  geometry/overlap.cpp
  contact/material.cpp
  contact/pair_parameters.cpp
  contact/contact_law.cpp
  contact/restitution.cpp
  integrate/integrator.cpp
  integrate/gear5.cpp
  integrate/velocity_verlet.cpp
  world/broad_phase.cpp
  world/checkpoint_codec.cpp
  world/load_control.cpp
  world/step_threads.cpp
  world/time_step.cpp
  world/world.cpp
  world/world_checkpoint.cpp
  world/world_contacts.cpp
  world/world_pairs.cpp
  physics/fracture/indentation.cpp
  physics/fracture/event_rule.cpp
  physics/fracture/grain_event_rule.cpp
  physics/fracture/fragment.cpp
  physics/fracture/surface_cut.cpp
  physics/fracture/fracture_module.cpp
  physics/fracture/fracture_module_state.cpp
  scene/standard_normal.cpp
  scene/grit.cpp
  scene/size_sampler.cpp
  scene/voronoi.cpp
  scene/grain_shapes.cpp
  physics/fluid/couette.cpp
  physics/fluid/fluid_forces.cpp
  physics/fluid/slurry_module.cpp
  scene/wire_saw_scene.cpp
  measure/removal_rate.cpp
  measure/student_t.cpp
  measure/event_log_rate.cpp
  ${kerf_student_t_table}
  measure/roughness.cpp
  measure/depth_statistics.cpp
)
target_include_directories(kerf_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
find_package(Threads REQUIRED)
target_link_libraries(kerf_engine PUBLIC kerf_options Threads::Threads PRIVATE kerf_engine_internals)

# Validation and benchmark cases (impacts, the shear cell, the dense stack, the stress table):
# scenes built in code for kerf-sim's accuracy and stress reports, the tests and the
# benchmarks. Not part of the engine a run or the server links.
add_library(kerf_cases STATIC
  cases/impacts.cpp
  cases/dense_squares.cpp
  cases/shear_cell.cpp
  cases/stress_cases.cpp
)
target_link_libraries(kerf_cases PUBLIC kerf_engine kerf_engine_internals)

# The scene message (kerf.v1.Scene): reading, defaults, validation, canonical text. Kept out
# of kerf_engine so that the physics core depends on no serialisation library.
add_library(kerf_spec STATIC
  spec/parameters.cpp
  spec/number_range.cpp
  spec/choice_names.cpp
  spec/declared_parameters.cpp
  spec/scene_file.cpp
  spec/scene_defaults.cpp
  spec/canonical_json.cpp
  spec/scene_to_world.cpp
  spec/scene_table.cpp
  spec/text_choices.cpp
)
target_link_libraries(kerf_spec PUBLIC kerf_engine kerf_proto kerf_proto_json PRIVATE kerf_engine_internals)

# docs/scenes.md, printed from scene.proto's (param) options: `kerf-scene-table docs/model.md`.
add_executable(kerf-scene-table spec/scene_table_main.cpp)
target_link_libraries(kerf-scene-table PRIVATE kerf_spec kerf_engine_internals)

# Run records: one HDF5 file per run (io/run_record.h). Kept out of kerf_engine so that the
# physics core depends on no file format library. HDF5::HDF5 is FindHDF5's imported target
# (CMake >= 3.19; Debian's serial build: C and C++ libraries, includes in
# /usr/include/hdf5/serial); as an imported target its headers are SYSTEM includes, so their
# warnings stay out of -Werror. run_record.h does not include HDF5, hence PRIVATE.
find_package(HDF5 REQUIRED COMPONENTS C CXX)
add_library(kerf_io STATIC
  io/run_record.cpp
  io/bounded_read.cpp
  io/durable_file.cpp
)
target_link_libraries(kerf_io PUBLIC kerf_engine PRIVATE HDF5::HDF5 kerf_engine_internals)

# The run loop (run/scene_run.h): shared by kerf-sim and the server's workers.
add_library(kerf_run STATIC
  run/scene_run.cpp
  run/run_checkpoint.cpp
  run/checkpoint_file.cpp
  run/run_messages.cpp
)
target_link_libraries(kerf_run PUBLIC kerf_spec kerf_io kerf_proto_json PRIVATE kerf_engine_internals)

add_executable(kerf-sim cli/kerf_sim.cpp cli/contact_demo.cpp cli/accuracy.cpp cli/plot.cpp
               cli/stress.cpp cli/run.cpp)
target_link_libraries(kerf-sim PRIVATE kerf_run kerf_cases nlohmann_json::nlohmann_json CLI11::CLI11)
# Plots come from the kerf Python package (cli/plot.h): an installed kerf-sim finds it under its
# prefix (KERF_INSTALL_PYTHONDIR, set with the install rules in the top CMakeLists.txt), one in
# a build tree through bin/kerf-python-path, which the top CMakeLists.txt writes.
