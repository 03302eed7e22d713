add_test(NAME report_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh ${CMAKE_SOURCE_DIR})
# interest.py reads models through the built package (curious.stats).
set_tests_properties(report_script PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
