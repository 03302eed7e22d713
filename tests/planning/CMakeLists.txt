# Tests of the planning layer.
curious_add_test(planning_test
  planner_test.cc
  prm_planner_test.cc
  rrt_connect_planner_test.cc
  geometric_planner_test.cc
  grow_wall_test.cc
)
target_link_libraries(planning_test PRIVATE curious_planning)
