# Tests of the bottom layer: the shared JSON reader, the seed streams, durations,
# directories and SHA-256.
curious_add_test(common_test json_file_test.cc seed_streams_test.cc duration_text_test.cc
  directories_test.cc sha256_test.cc)
target_link_libraries(common_test PRIVATE curious_common)
