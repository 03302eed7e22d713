# Tests of the agent layer.
curious_add_test(agent_test
  state_space_test.cc
  transition_model_test.cc
  value_iteration_test.cc
  incremental_value_iteration_test.cc
  explorer_test.cc
  model_io_test.cc
  state_growth_test.cc
  tried_outcomes_test.cc
  information_gain_test.cc
  little_sommer_world_test.cc
  oracle_model_test.cc
  parent_model_test.cc
)
target_link_libraries(agent_test PRIVATE curious_agent)
