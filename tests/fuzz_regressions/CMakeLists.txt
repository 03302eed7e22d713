# The fuzzers' findings (docs/fuzzing.md): each saved input replayed through its loader in
# the normal build, which must refuse it with the one-line error of its fix.
curious_add_test(fuzz_regressions_test fuzz_regressions_test.cc)
target_include_directories(fuzz_regressions_test PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)
target_compile_definitions(fuzz_regressions_test PRIVATE
  FUZZ_INPUTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/inputs")
target_link_libraries(fuzz_regressions_test PRIVATE curious_spec curious_exploration)
