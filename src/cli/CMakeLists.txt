# The command line, on top of every layer. Its commands that are not experiments (the demo,
# the physics and agent benchmarks, the state-graph study, launching the figure scripts)
# are a library of their own, so that tests can call them.
add_library(curious_cli_commands
  demo.cc
  physics_bench.cc
  agent_bench.cc
  graph_study.cc
  info_world.cc
  figure_scripts.cc
  run_verification.cc
)
target_include_directories(curious_cli_commands PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(curious_cli_commands PRIVATE CURIOUS_SOURCE_DIR="${CURIOUS_SOURCE_DIR}")
target_link_libraries(curious_cli_commands PUBLIC curious_exploration nlohmann_json::nlohmann_json)

add_executable(curious main.cc run_replay.cc trial_recordings.cc)
target_include_directories(curious PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(curious PRIVATE curious_cli_commands curious_spec curious_evaluation curious_study
  curious_render curious_viewer)
# The program lives at build/curious, as the README says.
set_target_properties(curious PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
