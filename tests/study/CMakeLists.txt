# Studies: the study file's reader and grid (gtest), and the runner end to end (shell).
curious_add_test(study_file_test study_file_test.cc)
target_link_libraries(study_file_test PRIVATE curious_study)
add_test(NAME study_runner COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_runner_test.sh
         ${CMAKE_SOURCE_DIR} $<TARGET_FILE:curious>)
set_tests_properties(study_runner PROPERTIES TIMEOUT 600)

# Studies (issue 26). slurm_study: a one-node Slurm cluster of the test's own runs the cluster
# check and, once `curious study` offers --slurm, a study under Slurm and locally, compared
# byte for byte. Its own limits end it before TIMEOUT, so its trap always stops the daemons.
add_test(NAME slurm_study COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh
                                  $<TARGET_FILE:curious> ${CMAKE_SOURCE_DIR})
set_tests_properties(slurm_study PROPERTIES TIMEOUT 300)
