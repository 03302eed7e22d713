# Studies as data: a study file (studies/*.yaml) read by the spec layer's reader, expanded
# into runs and run by one runner (docs/study-format.md).
add_library(curious_study
  study_file.cc
  study_plan.cc
  process.cc
  run_files.cc
  study_status.cc
  study_run.cc
  study_after.cc
  study_runner.cc
)
target_include_directories(curious_study PUBLIC ${CMAKE_SOURCE_DIR}/src)
# Stats scripts are files of the source tree's scripts/.
target_compile_definitions(curious_study PRIVATE CURIOUS_SOURCE_DIR="${CURIOUS_SOURCE_DIR}")
target_link_libraries(curious_study PUBLIC curious_spec PRIVATE curious_evaluation curious_run_store curious_common)
