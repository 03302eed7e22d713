# Specs: experiments and robot descriptions as data (YAML), read into the experiments
# layer's typed structs with every mistake a one-line error.
find_package(yaml-cpp REQUIRED)
add_library(curious_spec
  spec_node.cc
  robot_description.cc
  spec_keys.cc
  experiment_spec.cc
  spec_run.cc
  prepare_exploration.cc
  dynamics_fingerprint.cc
  stop_on_signal.cc
)
target_include_directories(curious_spec PUBLIC ${CMAKE_SOURCE_DIR}/src)
# The version a run database records (meta software_version): the project's, and the
# commit it was built from when the source is a git checkout.
execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} describe --always --dirty
                OUTPUT_VARIABLE CURIOUS_GIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
target_compile_definitions(curious_spec PRIVATE CURIOUS_SOURCE_DIR="${CURIOUS_SOURCE_DIR}"
  CURIOUS_VERSION="${PROJECT_VERSION} ${CURIOUS_GIT}")
target_link_libraries(curious_spec
  PUBLIC curious_exploration yaml-cpp
  PRIVATE curious_common nlohmann_json::nlohmann_json)
