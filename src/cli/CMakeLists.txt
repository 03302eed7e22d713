# The command line, on top of every layer.
add_executable(curious main.cc run_replay.cc)
target_include_directories(curious PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(curious PRIVATE curious_spec curious_evaluation curious_render curious_viewer)
# The program lives at build/curious, as the README says.
set_target_properties(curious PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
