cmake_minimum_required(VERSION 3.22)
project(curious VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The layers are static libraries that the Python module (a shared object) links too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(mujoco REQUIRED)
include(${CMAKE_SOURCE_DIR}/cmake/DebianMujoco.cmake)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
# Debian's libsqlite3-dev (3.40), for the run database; CMake's FindSQLite3.
find_package(SQLite3 REQUIRED)

# Where the shipped model files live, so tests and the program find them
# without being run from a particular directory.
set(CURIOUS_SOURCE_DIR "${CMAKE_SOURCE_DIR}")

enable_testing()
include(GoogleTest)

# Layers, bottom to top. Each depends only on the ones above it in this list.
add_subdirectory(src/common)
add_subdirectory(src/robot)
add_subdirectory(src/reactive)
add_subdirectory(src/agent)
add_subdirectory(src/planning)
add_subdirectory(src/run_store)
add_subdirectory(src/exploration)
add_subdirectory(src/spec)
add_subdirectory(src/evaluation)
add_subdirectory(src/study)
add_subdirectory(src/render)
add_subdirectory(src/viewer)
add_subdirectory(src/cli)
add_subdirectory(src/python)

add_subdirectory(tests)
add_subdirectory(bench)
