add_test(NAME report_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh ${CMAKE_SOURCE_DIR})
