# The scripts of scripts/ (pytest, Debian's /usr/bin/python3): each run on the smallest
# input that exercises it, and a check that every file there is named by some test. Two
# ctest entries so that `ctest -j 2` runs the statistics and the tools side by side.
set(CURIOUS_SCRIPT_TEST_ENV
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CURIOUS_BIN=$<TARGET_FILE:curious>;CURIOUS_BUILD_DIR=${CMAKE_BINARY_DIR};CURIOUS_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
add_test(NAME scripts_stats
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_study_stats.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_growth_study_stats.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_planner_scripts.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_table_ablation.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_table_spikes.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_accuracy_stats.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_plan_failures.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_every_script_tested.py)
add_test(NAME scripts_tools
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_plots.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_figure8.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_benchmarks.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_trial_strip.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_report_parent.py)
set_tests_properties(scripts_stats scripts_tools PROPERTIES ENVIRONMENT "${CURIOUS_SCRIPT_TEST_ENV}"
                     TIMEOUT 300)
