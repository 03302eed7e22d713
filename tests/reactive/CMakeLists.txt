# Tests of the reactive layer.
curious_add_test(reactive_test controller_test.cc)
target_link_libraries(reactive_test PRIVATE curious_reactive)
# The reactive layer on the iCub: its description and the shipped experiments' worlds.
curious_add_test(reactive_icub_test icub_fields_test.cc)
target_link_libraries(reactive_icub_test PRIVATE curious_spec)
