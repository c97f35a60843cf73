# A project that uses an installed tandem, as a library user's would:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<tandem's install prefix>
cmake_minimum_required(VERSION 3.22)
project(tandem_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(tandem 0.1 REQUIRED)

# Example 1 built against the installed library, in one translation unit that first includes
# every installed public header: what the install ships compiles with nothing but Eigen
# (install_test.cmake checks that nothing else is included).
get_target_property(include_dirs tandem::tandem INTERFACE_INCLUDE_DIRECTORIES)
set(source ${CMAKE_CURRENT_BINARY_DIR}/plan_scene.cpp)
file(WRITE ${source} "// generated: every public header of tandem, then examples/01_plan_scene.cpp\n")
foreach(dir ${include_dirs})
  file(GLOB_RECURSE headers RELATIVE ${dir} ${dir}/tandem/*.hpp)
  foreach(header ${headers})
    file(APPEND ${source} "#include <${header}>\n")
  endforeach()
endforeach()
file(APPEND ${source} "#include \"${CMAKE_CURRENT_SOURCE_DIR}/../01_plan_scene.cpp\"\n")
add_executable(plan_scene ${source})
target_link_libraries(plan_scene PRIVATE tandem::tandem)
