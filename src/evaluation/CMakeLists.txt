# The evaluation layer: measures what the experiments learned and how safe the reactive
# layer is (plan trials, the PRM's validity check, the safety check), on the experiments'
# rigs and agents.
add_library(curious_evaluation
  plan_validity.cc
  trial_bench.cc
  plan_trials.cc
  plan_statistics.cc
  planner_comparison.cc
  plan_report.cc
  run_model.cc
  paired_tests.cc
  target_trials.cc
  hand_target_trials.cc
  safety_check.cc
  oracle_world.cc
  oracle_build.cc
  run_missing_information.cc
)
target_include_directories(curious_evaluation PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(curious_evaluation
  PUBLIC curious_exploration curious_spec curious_planning curious_common nlohmann_json::nlohmann_json)
