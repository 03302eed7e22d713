# Specs: experiments and robot descriptions as data (YAML), read into the experiments
# layer's typed structs with every mistake a one-line error.
find_package(yaml-cpp REQUIRED)
add_library(curious_spec
  spec_node.cc
  robot_description.cc
  experiment_spec.cc
)
target_include_directories(curious_spec PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(curious_spec PRIVATE CURIOUS_SOURCE_DIR="${CURIOUS_SOURCE_DIR}")
target_link_libraries(curious_spec
  PUBLIC curious_experiments yaml-cpp
  PRIVATE curious_common nlohmann_json::nlohmann_json)
