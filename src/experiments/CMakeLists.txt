# The experiments layer: wires agents to the reactive layer on the simulated iCub and
# records what happens.
add_library(curious_experiments
  world.cc
  part_agent.cc
  output_dir.cc
  agent_bench.cc
  agent_stepper.cc
  environment.cc
  exploration.cc
  physics_bench.cc
  demo.cc
  figure_scripts.cc
  body_events.cc
  graph_study.cc
  run_database.cc
)
target_include_directories(curious_experiments PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(curious_experiments PRIVATE
  CURIOUS_SOURCE_DIR="${CURIOUS_SOURCE_DIR}")
target_link_libraries(curious_experiments
  PUBLIC curious_reactive curious_agent curious_planning nlohmann_json::nlohmann_json)
# The run database (run.sqlite) is this layer's own business.
target_link_libraries(curious_experiments PRIVATE SQLite::SQLite3)
