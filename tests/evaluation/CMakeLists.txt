# Tests of the evaluation layer: plan trials, the PRM's validity check, typed results.
curious_add_test(plan_trials_test plan_trials_test.cc)
target_link_libraries(plan_trials_test PRIVATE curious_evaluation)
curious_add_test(evaluation_test typed_results_test.cc)
target_link_libraries(evaluation_test PRIVATE curious_evaluation)
curious_add_test(paired_tests_test paired_tests_test.cc)
target_link_libraries(paired_tests_test PRIVATE curious_evaluation)
