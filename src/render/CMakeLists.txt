# Pictures of the robot: offscreen renders with OSMesa, the pose composite of Figure 8,
# PNG files, and the `curious render` command's work.
find_package(PNG REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

add_library(curious_render
  renderer.cc
  composite.cc
  png.cc
  render_run.cc
  trajectory.cc
  pose_window.cc
  stand.cc
  geom_extent.cc
  hand_heights.cc
  video.cc
)
target_include_directories(curious_render PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_include_directories(curious_render PRIVATE ${OSMESA_INCLUDE_DIR})
target_link_libraries(curious_render
  PUBLIC mujoco::mujoco curious_robot nlohmann_json::nlohmann_json
  PRIVATE ${OSMESA_LIBRARY} PNG::PNG curious_common)
