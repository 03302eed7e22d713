# The command line, on top of every layer.
add_executable(curious main.cc)
target_link_libraries(curious PRIVATE curious_spec curious_evaluation curious_render)
# The program lives at build/curious, as the README says.
set_target_properties(curious PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The version a run database records (meta software_version): the project's, and the
# commit it was built from when the source is a git checkout.
execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} describe --always --dirty
                OUTPUT_VARIABLE CURIOUS_GIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
target_compile_definitions(curious PRIVATE
  CURIOUS_VERSION="${PROJECT_VERSION} ${CURIOUS_GIT}")
