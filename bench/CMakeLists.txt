# Benchmarks (Google Benchmark). Speed goals live here, never in tests.
add_executable(agent_bench agent_benchmark.cc)
target_link_libraries(agent_bench PRIVATE curious_agent benchmark::benchmark)
add_executable(planning_bench planning_benchmark.cc)
target_link_libraries(planning_bench PRIVATE curious_planning benchmark::benchmark)

add_executable(physics_bench physics_benchmark.cc)
target_link_libraries(physics_bench PRIVATE curious_spec benchmark::benchmark)


add_executable(run_database_bench run_database_benchmark.cc)
target_link_libraries(run_database_bench PRIVATE curious_run_store benchmark::benchmark)

# Stepping the environment from C++, against the same from Python (scripts/python_bench.sh).
add_executable(environment_bench environment_benchmark.cc)
target_link_libraries(environment_bench PRIVATE curious_spec)
