# Specs and robot descriptions: reading, checking, writing.
curious_add_test(spec_test spec_test.cc)
target_link_libraries(spec_test PRIVATE curious_spec)
# The preparation of an exploration: a resume's key-by-key check, the stop on a signal.
curious_add_test(prepare_exploration_test prepare_exploration_test.cc)
target_link_libraries(prepare_exploration_test PRIVATE curious_spec)
