# kerf-server: the gRPC job service, its SQLite queue and result store, the worker pool.
find_package(gRPC CONFIG REQUIRED)  # imported targets are per directory
# OpenSSL: libcrypto for the token digests (access/), libssl for the HTTP gateway's TLS; both
# PRIVATE, no header of ours names their types.
find_package(OpenSSL REQUIRED COMPONENTS Crypto SSL)
add_subdirectory(store)

# Who may do what: the token file, the loopback rule for a server without one, the log of
# refused attempts. Shared by the gRPC services and the HTTP gateway.
add_library(kerf_access STATIC access/access.cpp access/loopback.cpp access/refusal_log.cpp)
target_include_directories(kerf_access PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kerf_access PUBLIC kerf_store PRIVATE kerf_options OpenSSL::Crypto)

# The service over the engine's run loop; the gRPC layer is only job_service, the reactors
# and status. Kept a library so that tests can drive a JobManager without a network.
add_library(kerf_service STATIC
  service/caller_check.cpp
  service/download_reactor.cpp
  service/job_feed.cpp
  service/job_journal.cpp
  service/job_manager.cpp
  service/job_service.cpp
  service/limits.cpp
  service/local_executors.cpp
  service/random_id.cpp
  service/record_archive.cpp
  service/record_bound.cpp
  service/record_pruner.cpp
  service/scheduler.cpp
  service/service_error.cpp
  service/scheduler_leases.cpp
  service/status.cpp
  service/watch_reactor.cpp
  service/worker_result_check.cpp
  service/worker_service.cpp
)
target_include_directories(kerf_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kerf_service PUBLIC kerf_access kerf_store kerf_run kerf_service_proto PRIVATE kerf_options)

# The HTTP gateway (--http) and the web dashboard it serves: clients/web's files, built into
# the server by embed_web_assets.cmake so that it serves them wherever it is installed.
set(KERF_WEB_FILES index.html dashboard.mjs dashboard.css student_t_975.json)
set(KERF_WEB_ROOT ${PROJECT_SOURCE_DIR}/clients/web)
list(TRANSFORM KERF_WEB_FILES PREPEND ${KERF_WEB_ROOT}/ OUTPUT_VARIABLE kerf_web_paths)
# The example scenes too, at /scenes/NAME.json: the dashboard submits from them.
file(GLOB kerf_scene_paths CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/scenes/*.json)
set(kerf_scene_entries "")
foreach(scene IN LISTS kerf_scene_paths)
  get_filename_component(scene_name ${scene} NAME)
  list(APPEND kerf_scene_entries "scenes/${scene_name}=${scene}")
endforeach()
list(APPEND kerf_web_paths ${kerf_scene_paths})
list(JOIN KERF_WEB_FILES "," kerf_web_list)
list(JOIN kerf_scene_entries "," kerf_scene_list)
string(APPEND kerf_web_list ",${kerf_scene_list}")
set(kerf_web_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/web_assets.cpp)
add_custom_command(
  OUTPUT ${kerf_web_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${kerf_web_cpp} -DROOT=${KERF_WEB_ROOT} -DFILES=${kerf_web_list}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/http/embed_web_assets.cmake
  DEPENDS ${kerf_web_paths} ${CMAKE_CURRENT_SOURCE_DIR}/http/embed_web_assets.cmake
  COMMENT "Embedding the web dashboard (clients/web)"
  VERBATIM)
add_library(kerf_http STATIC http/http_request.cpp http/http_server.cpp http/transport.cpp http/tls_context.cpp
  http/gateway.cpp http/gateway_access.cpp http/gateway_writes.cpp http/sessions.cpp http/time_series_json.cpp
  ${kerf_web_cpp})
target_include_directories(kerf_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kerf_http PUBLIC kerf_service PRIVATE kerf_options nlohmann_json::nlohmann_json OpenSSL::SSL)

add_executable(kerf-server main.cpp server_options.cpp server_security.cpp)
target_link_libraries(kerf-server PRIVATE kerf_service kerf_http gRPC::grpc++_reflection kerf_options CLI11::CLI11)

# kerf-worker: runs a server's queued jobs on another machine (worker.proto), with the engine's
# run loop and the service's message conversions.
add_executable(kerf-worker worker/main.cpp worker/worker_options.cpp worker/leased_run.cpp)
target_include_directories(kerf-worker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/worker)
target_link_libraries(kerf-worker PRIVATE kerf_service kerf_channel kerf_options CLI11::CLI11)
