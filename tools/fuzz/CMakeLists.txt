# The scene-parser fuzzer: a standalone clang build of the parser sources only.
#   CXX=clang++ cmake -S tools/fuzz -B build-fuzz && cmake --build build-fuzz -j2
cmake_minimum_required(VERSION 3.22)
project(tandem_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzzer needs clang (CXX=clang++)")
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_executable(scene_fuzzer scene_fuzzer.cpp
  ${root}/src/io/scene_loader.cpp ${root}/src/io/scene_geometry.cpp ${root}/src/io/scene_settings.cpp
  ${root}/src/io/yaml_reader.cpp ${root}/src/io/yaml_document.cpp ${root}/src/io/number_expression.cpp
  ${root}/src/generator/limits.cpp)
target_include_directories(scene_fuzzer PRIVATE ${root}/include ${root}/src)
target_compile_options(scene_fuzzer PRIVATE -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(scene_fuzzer PRIVATE Eigen3::Eigen yaml-cpp)
