add_executable(curious main.cc)
target_link_libraries(curious PRIVATE curious_robot)
# The program lives at build/curious, as the README says.
set_target_properties(curious PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
