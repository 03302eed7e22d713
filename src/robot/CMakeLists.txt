# The robot layer: the Robot interface and the simulated hardware behind it.
add_library(curious_robot
  robot.cc
  mjcf.cc
  sim_robot.cc
  box_contact.cc
  moving_body.cc
)
target_include_directories(curious_robot PUBLIC ${CMAKE_SOURCE_DIR}/src)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
target_link_libraries(curious_robot PUBLIC mujoco::mujoco PRIVATE PkgConfig::TINYXML2 curious_common)
