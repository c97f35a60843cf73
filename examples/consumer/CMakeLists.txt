# A project that uses an installed tandem, as a library user's would:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<tandem's install prefix>
cmake_minimum_required(VERSION 3.22)
project(tandem_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(tandem 0.1 REQUIRED)

# Example 1, built against the installed library.
add_executable(plan_scene ../01_plan_scene.cpp)
target_link_libraries(plan_scene PRIVATE tandem::tandem)

# Every installed public header, in one translation unit: what the install ships compiles with
# nothing but Eigen (install_test.cmake checks that nothing else is included).
get_target_property(include_dirs tandem::tandem INTERFACE_INCLUDE_DIRECTORIES)
set(all_headers ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
file(WRITE ${all_headers} "")
foreach(dir ${include_dirs})
  file(GLOB_RECURSE headers RELATIVE ${dir} ${dir}/tandem/*.hpp)
  foreach(header ${headers})
    file(APPEND ${all_headers} "#include <${header}>\n")
  endforeach()
endforeach()
add_library(header_check OBJECT ${all_headers})
target_link_libraries(header_check PRIVATE tandem::tandem)
