# The bottom layer: small helpers every other layer may use (no robot, no agent).
add_library(curious_common json_file.cc duration_text.cc directories.cc sha256.cc)
target_include_directories(curious_common PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(curious_common PUBLIC nlohmann_json::nlohmann_json)
