# Tests of the bottom layer: the shared JSON reader and the seed streams.
curious_add_test(common_test json_file_test.cc seed_streams_test.cc)
target_link_libraries(common_test PRIVATE curious_common)
