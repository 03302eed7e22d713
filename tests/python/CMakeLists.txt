# The Python package's tests (pytest, Debian's /usr/bin/python3), against the module in
# build/python; python_reference_run is the C++ half of the explorer comparison.
add_executable(python_reference_run reference_run.cc)
target_link_libraries(python_reference_run PRIVATE curious_spec)
add_test(NAME python_api
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_api PROPERTIES ENVIRONMENT
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CURIOUS_BIN=$<TARGET_FILE:curious>;CURIOUS_REFERENCE_RUN=$<TARGET_FILE:python_reference_run>;CURIOUS_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
