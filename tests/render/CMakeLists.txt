# Tests of the render layer: offscreen pictures, the pose composite, PNG files and the
# `curious render` command's work.
curious_add_test(render_test renderer_test.cc render_run_test.cc)
target_link_libraries(render_test PRIVATE curious_render curious_spec)
