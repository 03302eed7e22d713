# Tests of the reactive layer.
curious_add_test(reactive_test controller_test.cc icub_fields_test.cc)
target_link_libraries(reactive_test PRIVATE curious_reactive)
