# The fuzz harnesses (docs/fuzzing.md): a project of its own, which scripts/fuzz.sh
# configures into build-fuzz/ with clang, so that clang and the sanitizers never reach the
# normal build or `make test`. It compiles the layers the loaders live in from src/, every
# object with AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer's coverage.
cmake_minimum_required(VERSION 3.22)
project(curious_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
get_filename_component(CURIOUS_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

# UBSan findings abort (no recovery), so libFuzzer saves the input as it does for ASan's.
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all)
add_compile_options(-O1 -g -fno-omit-frame-pointer ${sanitizers} -fsanitize=fuzzer-no-link
                    -Wall -Wextra -Wpedantic)
add_link_options(${sanitizers})

find_package(mujoco REQUIRED)
include(${CURIOUS_ROOT}/cmake/DebianMujoco.cmake)
find_package(nlohmann_json REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ompl REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

# The layers up to spec, whole: a static library, so each harness links only the objects
# its loader reaches.
set(sources)
foreach(layer common robot reactive agent planning run_store exploration spec)
  file(GLOB layer_sources CONFIGURE_DEPENDS "${CURIOUS_ROOT}/src/${layer}/*.cc")
  list(APPEND sources ${layer_sources})
endforeach()
add_library(curious_loaders STATIC ${sources})
target_include_directories(curious_loaders PUBLIC "${CURIOUS_ROOT}/src")
target_include_directories(curious_loaders SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_compile_definitions(curious_loaders PUBLIC CURIOUS_SOURCE_DIR="${CURIOUS_ROOT}"
  CURIOUS_VERSION="fuzz")  # what a run database would record; the harnesses write none
target_link_libraries(curious_loaders PUBLIC
  mujoco::mujoco nlohmann_json::nlohmann_json yaml-cpp SQLite::SQLite3 PkgConfig::TINYXML2
  ${OMPL_LIBRARIES} Threads::Threads)

# One harness per loader: name, and its Loader in fuzz/loaders.h.
foreach(pair model:kModel samples:kSamples reactive_config:kReactiveConfig spec:kSpec
             robot_description:kRobotDescription run_database:kRunDatabase oracle:kOracle)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 name)
  list(GET pair 1 loader)
  add_executable(fuzz_${name} fuzzer.cc)
  target_compile_definitions(fuzz_${name} PRIVATE
    CURIOUS_FUZZ_LOADER=${loader} CURIOUS_FUZZ_NAME="${name}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE curious_loaders)
endforeach()
