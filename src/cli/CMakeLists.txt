# The command line, on top of every layer.
add_executable(curious main.cc)
target_link_libraries(curious PRIVATE curious_spec curious_evaluation curious_render)
# The program lives at build/curious, as the README says.
set_target_properties(curious PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
