# Fails when DOC (docs/scenes.md) is not what TABLE_TOOL (kerf-scene-table) prints from MODEL.
execute_process(COMMAND ${TABLE_TOOL} ${MODEL} OUTPUT_VARIABLE printed RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "kerf-scene-table failed (${status})")
endif()
file(READ ${DOC} committed)
if(NOT printed STREQUAL committed)
  message(FATAL_ERROR "${DOC} is not the table of scene.proto; print it anew:\n"
                      "  kerf-scene-table docs/model.md > docs/scenes.md")
endif()
