# Tests of the robot layer.

curious_add_test(robot_sim_test sim_robot_test.cc)
target_link_libraries(robot_sim_test PRIVATE curious_robot)
