# The live viewer (--view): a GLFW window (Debian's libglfw3-dev) with MuJoCo's rendering,
# on top of the experiments layer, beside render.
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED)

add_library(curious_viewer viewer.cc)
target_include_directories(curious_viewer PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(curious_viewer
  PUBLIC mujoco::mujoco curious_robot curious_exploration
  PRIVATE glfw OpenGL::GL)
