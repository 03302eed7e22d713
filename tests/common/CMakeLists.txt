# Tests of the bottom layer: the shared JSON reader.
curious_add_test(common_test json_file_test.cc)
target_link_libraries(common_test PRIVATE curious_common)
