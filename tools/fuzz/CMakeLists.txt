# The fuzzers: a standalone clang build of the sources they reach only.
#   CXX=clang++ cmake -S tools/fuzz -B build-fuzz && cmake --build build-fuzz -j2
# - scene_fuzzer: the scene parser (YAML text to SceneModel), with the loader's file checks;
# - request_fuzzer: the service's request parsing (JSON body to a plan request).
cmake_minimum_required(VERSION 3.22)
project(tandem_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzzer needs clang (CXX=clang++)")
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(octomap REQUIRED)
find_package(assimp REQUIRED)
set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
# Unity sources, as the main build (its CMakeLists.txt, TANDEM_UNITY_BUILD).
set(CMAKE_UNITY_BUILD ON)
set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
set(flags -O1 -gline-tables-only -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)

# The scene parser and the loader's mesh and map checks, shared by both fuzzers.
add_library(fuzz_parser STATIC
  ${root}/src/io/scene_loader.cpp ${root}/src/io/scene_geometry.cpp ${root}/src/io/scene_settings.cpp ${root}/src/io/scene_route.cpp
  ${root}/src/io/yaml_reader.cpp ${root}/src/io/yaml_document.cpp ${root}/src/io/number_expression.cpp
  ${root}/src/geometry/mesh_loader.cpp ${root}/src/geometry/voxel_map.cpp ${root}/src/geometry/convex_distance.cpp
  ${root}/src/generator/limits.cpp ${root}/src/io/origin.cpp)
target_include_directories(fuzz_parser PUBLIC ${root}/include ${root}/src ${OCTOMAP_INCLUDE_DIRS})
target_compile_options(fuzz_parser PUBLIC ${flags})
target_link_libraries(fuzz_parser PUBLIC Eigen3::Eigen yaml-cpp fcl ${OCTOMAP_LIBRARIES} assimp::assimp)

add_executable(scene_fuzzer scene_fuzzer.cpp)
target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(scene_fuzzer PRIVATE fuzz_parser)

add_executable(request_fuzzer request_fuzzer.cpp
  ${root}/src/service/plan_request.cpp ${root}/src/service/scene_root.cpp ${root}/src/planning/start_state.cpp
  ${root}/src/timing/timing_input.cpp)
target_compile_definitions(request_fuzzer PRIVATE TANDEM_SOURCE_DIR="${root}")
target_link_options(request_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(request_fuzzer PRIVATE fuzz_parser nlohmann_json::nlohmann_json)
