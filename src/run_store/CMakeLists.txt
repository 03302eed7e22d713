# The run store: a run's database (run.sqlite) and its directory, below the exploration
# loop that writes them and the tools that read them.
add_library(curious_run_store run_database.cc output_dir.cc derived_files.cc)
target_include_directories(curious_run_store PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(curious_run_store PUBLIC curious_common nlohmann_json::nlohmann_json)
# SQLite is this library's own business.
target_link_libraries(curious_run_store PRIVATE SQLite::SQLite3)
