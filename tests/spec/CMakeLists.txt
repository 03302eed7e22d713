# Specs and robot descriptions: reading, checking, writing.
curious_add_test(spec_test spec_test.cc filled_spec_test.cc)
target_link_libraries(spec_test PRIVATE curious_spec)
