include(GoogleTest)

# One test program per engine concern; ctest sees every test case by name.
function(kerf_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE kerf_engine GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST)
endfunction()

kerf_unit_test(test_geometry
  geometry/polygon_properties_test.cpp
  geometry/polygon_validation_test.cpp
  geometry/overlap_closed_form_test.cpp
  geometry/overlap_invariance_test.cpp
  geometry/overlap_degenerate_test.cpp
  geometry/overlap_property_test.cpp
)
kerf_unit_test(test_contact
  contact/pair_parameters_test.cpp
  contact/contact_law_test.cpp
  contact/material_test.cpp
)
kerf_unit_test(test_integrate
  integrate/integrator_test.cpp
  integrate/convergence_test.cpp
  integrate/checkpoint_test.cpp
)
kerf_unit_test(test_world
  world/broad_phase_test.cpp
  world/checkpoint_test.cpp
  world/corner_impact_test.cpp
  world/determinism_test.cpp
  world/flat_impact_test.cpp
  world/fracture_run_test.cpp
  world/gas_energy_test.cpp
  world/oblique_impact_test.cpp
  world/periodic_seam_test.cpp
  world/stress_test.cpp
)
kerf_unit_test(test_scene_spec
  scene_spec/scene_spec_test.cpp
)
target_link_libraries(test_scene_spec PRIVATE kerf_scene_spec)
target_compile_definitions(test_scene_spec PRIVATE KERF_SCENES_DIR="${PROJECT_SOURCE_DIR}/engine/scenes")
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
)
kerf_unit_test(test_fracture
  fracture/indentation_test.cpp
  fracture/event_rule_test.cpp
  fracture/fragment_test.cpp
  fracture/surface_cut_test.cpp
  fracture/surface_cut_random_test.cpp
)
kerf_unit_test(test_measure
  measure/removal_rate_test.cpp
  measure/removal_rate_coverage_test.cpp
  measure/roughness_test.cpp
  measure/preston_test.cpp
  measure/depth_statistics_test.cpp
  measure/surface_after_cut_test.cpp
)
