# Tests of the robot layer.

curious_add_test(robot_sim_test sim_robot_test.cc)
target_link_libraries(robot_sim_test PRIVATE curious_robot)

curious_add_test(robot_model_test model_test.cc)
target_link_libraries(robot_model_test PRIVATE curious_robot mujoco::mujoco Eigen3::Eigen)

curious_add_test(robot_box_contact_test box_contact_test.cc)
target_link_libraries(robot_box_contact_test PRIVATE curious_robot mujoco::mujoco)
