# Specs and robot descriptions: reading, checking, writing.
curious_add_test(spec_test spec_test.cc filled_spec_test.cc spec_keys_test.cc)
target_link_libraries(spec_test PRIVATE curious_spec)
# --experiment NAME for every shipped spec, by the name it gives itself.
add_test(NAME experiment_names COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/experiment_names_test.sh
         ${CMAKE_SOURCE_DIR} $<TARGET_FILE:curious>)
# The preparation of an exploration: a resume's key-by-key check, the dynamics fingerprint,
# the stop on a signal.
curious_add_test(prepare_exploration_test prepare_exploration_test.cc dynamics_fingerprint_test.cc)
target_link_libraries(prepare_exploration_test PRIVATE curious_spec)
