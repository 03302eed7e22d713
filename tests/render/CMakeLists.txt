# Tests of the render layer: offscreen pictures, the pose composite, PNG files and the
# `curious render` command's work.
curious_add_test(render_test renderer_test.cc render_run_test.cc replay_test.cc pose_window_test.cc
  stand_test.cc)
target_link_libraries(render_test PRIVATE curious_render curious_spec)
# render --video (issue 17): ffprobe reads the MP4 with the duration and frame rate asked.
add_test(NAME render_video COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/video_test.sh $<TARGET_FILE:curious>)
