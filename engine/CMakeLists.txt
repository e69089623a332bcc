# The engine: a library with no dependency on the service (no gRPC, no SQLite), and kerf-sim.
add_library(kerf_engine STATIC
  geometry/polygon.cpp
  geometry/sutherland_hodgman.cpp
  geometry/separating_axis.cpp
  geometry/overlap.cpp
  contact/material.cpp
  contact/pair_parameters.cpp
  contact/contact_law.cpp
)
target_include_directories(kerf_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kerf_engine PUBLIC kerf_options)

add_executable(kerf-sim cli/kerf_sim.cpp cli/contact_demo.cpp)
target_link_libraries(kerf-sim PRIVATE kerf_engine)
