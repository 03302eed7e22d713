# The agent layer: state-action space, learned model, value iteration, explorers.
add_library(curious_agent
  state_space.cc
  transition_model.cc
  value_iteration.cc
  incremental_value_iteration.cc
  explorer.cc
  state_growth.cc
  model_io.cc
  tried_outcomes.cc
  information_gain.cc
  little_sommer_world.cc
  oracle_model.cc
  missing_information.cc
  parent_model.cc
  parent_explorer.cc
)
target_include_directories(curious_agent PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(curious_agent PUBLIC curious_common nlohmann_json::nlohmann_json)
