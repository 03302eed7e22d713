# Studies: the study file's reader and grid (gtest), and the runner end to end (shell).
curious_add_test(study_file_test study_file_test.cc)
target_link_libraries(study_file_test PRIVATE curious_study)
add_test(NAME study_runner COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_runner_test.sh
         ${CMAKE_SOURCE_DIR} $<TARGET_FILE:curious>)
set_tests_properties(study_runner PROPERTIES TIMEOUT 300)
