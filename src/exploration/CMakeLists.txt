# The exploration loop and its rig: wires agents to the reactive layer on a simulated robot
# and records what happens in the run store.
add_library(curious_exploration
  world.cc
  part_agent.cc
  agent_stepper.cc
  environment.cc
  exploration.cc
  hierarchy.cc
  body_events.cc
)
target_include_directories(curious_exploration PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(curious_exploration
  PUBLIC curious_reactive curious_agent curious_run_store nlohmann_json::nlohmann_json)
