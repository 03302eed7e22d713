# The generic layers hold no robot's names: every robot's live in robots/NAME/.
foreach(robot icub mujoco-humanoid)
  # The generic layers and the benchmarks on them.
  add_test(NAME no_robot_names_${robot}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/no_robot_names.py
                   ${CMAKE_SOURCE_DIR}/robots/${robot} ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/bench)
endforeach()
# The test of the test: a file with planted names is refused.
add_test(NAME no_robot_names_finds_planted_names
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/no_robot_names.py
                 ${CMAKE_SOURCE_DIR}/robots/icub ${CMAKE_CURRENT_SOURCE_DIR}/planted)
set_tests_properties(no_robot_names_finds_planted_names PROPERTIES
                     PASS_REGULAR_EXPRESSION "planted.cc:3: .*planted.cc:4: name fragment.*planted.cc:7: .*planted.cc:8: name fragment.*planted.cc:9: \"icub\"")
