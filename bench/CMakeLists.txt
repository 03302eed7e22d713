# Benchmarks (Google Benchmark). Speed goals live here, never in tests.
add_executable(agent_bench agent_bench.cc)
target_link_libraries(agent_bench PRIVATE curious_agent benchmark::benchmark)
add_executable(planning_bench planning_bench.cc)
target_link_libraries(planning_bench PRIVATE curious_planning benchmark::benchmark)
