# kerf, the command-line client of kerf-server. It depends on the service definition only
# (kerf_service_proto), never on the engine or the server (clients -> proto <- server).
# The logic is the library kerf_client, so that tests/unit/client tests it without a server;
# the executable is main.cpp over it.
add_library(kerf_client STATIC
  artifact_file.cpp
  commands_cancel.cpp
  commands_download.cpp
  commands_list.cpp
  commands_query.cpp
  commands_submit.cpp
  commands_watch.cpp
  connection.cpp
  error_report.cpp
  exit_codes.cpp
  job_outcome.cpp
  number_format.cpp
  option_values.cpp
  options.cpp
  output_csv.cpp
  output_json.cpp
  output_text.cpp
  progress_bar.cpp
  result_columns.cpp
  scene_input.cpp
  text_table.cpp
  usage.cpp
  watch_stream.cpp
)
target_include_directories(kerf_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kerf_client PUBLIC kerf_service_proto kerf_proto_json kerf_channel PRIVATE kerf_options CLI11::CLI11)

add_executable(kerf main.cpp)
target_link_libraries(kerf PRIVATE kerf_client kerf_options)
set_target_properties(kerf PROPERTIES OUTPUT_NAME kerf)
