# The generic layers hold no robot's names: every robot's live in robots/NAME/.
foreach(robot icub mujoco-humanoid)
  add_test(NAME no_robot_names_${robot}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/no_robot_names.py
                   ${CMAKE_SOURCE_DIR}/robots/${robot} ${CMAKE_SOURCE_DIR}/src)
endforeach()
# The test of the test: a file with planted names is refused.
add_test(NAME no_robot_names_finds_planted_names
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/no_robot_names.py
                 ${CMAKE_SOURCE_DIR}/robots/icub ${CMAKE_CURRENT_SOURCE_DIR}/planted)
set_tests_properties(no_robot_names_finds_planted_names PROPERTIES
                     PASS_REGULAR_EXPRESSION "planted.cc:3: \"right_arm\".*planted.cc:4: name fragment")
