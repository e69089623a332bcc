# kerf-server: the gRPC job service, its SQLite queue and result store, the worker pool.
find_package(gRPC CONFIG REQUIRED)  # imported targets are per directory
add_subdirectory(store)

# The service over the engine's run loop; the gRPC layer is only job_service, the reactors
# and status. Kept a library so that tests can drive a JobManager without a network.
add_library(kerf_service STATIC
  service/conversions.cpp
  service/download_reactor.cpp
  service/job_feed.cpp
  service/job_manager.cpp
  service/job_service.cpp
  service/limits.cpp
  service/status.cpp
  service/watch_reactor.cpp
)
target_include_directories(kerf_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kerf_service PUBLIC kerf_store kerf_run kerf_service_proto PRIVATE kerf_options)

add_executable(kerf-server main.cpp server_options.cpp)
target_link_libraries(kerf-server PRIVATE kerf_service gRPC::grpc++_reflection kerf_options)
