# One test executable per layer; each folder owns its own list.
function(curious_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    CURIOUS_SOURCE_DIR="${CURIOUS_SOURCE_DIR}"
    CURIOUS_BINARY="$<TARGET_FILE:curious>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(robot)
add_subdirectory(reactive)
add_subdirectory(agent)
add_subdirectory(experiments)
add_subdirectory(spec)
add_subdirectory(fuzz_regressions)
add_subdirectory(evaluation)
add_subdirectory(planning)
add_subdirectory(render)
add_subdirectory(viewer)
add_subdirectory(layering)
add_subdirectory(python)
