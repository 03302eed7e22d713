# The live viewer (issue 17): a window under Xvfb that shows the robot, and --view without
# a display refused in one line before anything runs.
add_test(NAME viewer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh $<TARGET_FILE:curious>)
