# The engine's public face holds: code beside the server (linked as the server is) can include
# include/kerf/ but not the engine's own headers. Each file is compiled on its own, by ctest,
# from targets left out of the build; the twin that compiles shows that the failing one fails
# for its include, not for anything else.
add_library(layering_public_face OBJECT EXCLUDE_FROM_ALL uses_the_public_face.cpp)
target_link_libraries(layering_public_face PRIVATE kerf_service)
add_library(layering_reach_into_world OBJECT EXCLUDE_FROM_ALL reaches_into_world.cpp)
target_link_libraries(layering_reach_into_world PRIVATE kerf_service)

add_test(NAME layering.public_face_compiles
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_public_face)
add_test(NAME layering.reach_into_world_does_not_compile
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_reach_into_world)
set_tests_properties(layering.reach_into_world_does_not_compile PROPERTIES
                     PASS_REGULAR_EXPRESSION "world/world\\.h: No such file")
# One build in the tree at a time.
set_tests_properties(layering.public_face_compiles layering.reach_into_world_does_not_compile
                     PROPERTIES RESOURCE_LOCK build_tree)
