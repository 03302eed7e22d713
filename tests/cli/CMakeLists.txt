# The command line's contracts that belong to no layer's tests: `curious render` over a
# window of robot time (issue 30), its new options and their one-line errors.
add_test(NAME cli_render_window
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_window_test.sh $<TARGET_FILE:curious>)
set_tests_properties(cli_render_window PROPERTIES TIMEOUT 600)
