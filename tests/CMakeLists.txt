find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per module folder (tests/<module>/*.cpp); a folder added by a
# new module is picked up without editing this file. Each folder's sources compile once, into an
# object library, and link into `test_<module>` (against the library) and, with
# TANDEM_SANITIZED_TESTS, into `test_<module>_sanitized` (against the sanitized library, running
# the sanitized tool: tests/support/cli_path.hpp). Their tests are `<module>.*` and
# `sanitized.<module>.*` (label `sanitized`).
set(TANDEM_TEST_LINKS GTest::gtest_main fcl ${OCTOMAP_LIBRARIES} assimp::assimp yaml-cpp nlohmann_json::nlohmann_json)
find_package(PNG REQUIRED)  # the report's screenshot checks decode PNG (Debian: libpng-dev)

# The program `program` of a module folder's test objects, linked against `library`, run after `cli` is built.
function(tandem_add_test_program module program library cli)
  add_executable(${program} ${ARGN} $<TARGET_OBJECTS:test_${module}_objects>)
  target_link_libraries(${program} PRIVATE ${library} ${TANDEM_TEST_LINKS})
  if(module STREQUAL "report")
    target_link_libraries(${program} PRIVATE PNG::PNG)
  endif()
  add_dependencies(${program} ${cli})
endfunction()

file(GLOB TANDEM_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TANDEM_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND NOT ${dir} MATCHES "/data$")
    get_filename_component(module ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources)
      add_library(test_${module}_objects OBJECT ${sources})
      target_include_directories(test_${module}_objects PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests
                                 ${OCTOMAP_INCLUDE_DIRS})
      target_link_libraries(test_${module}_objects PRIVATE tandem::tandem ${TANDEM_TEST_LINKS})
      if(module STREQUAL "report")
        target_link_libraries(test_${module}_objects PRIVATE PNG::PNG)
      endif()
      target_compile_definitions(test_${module}_objects PRIVATE
        TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        TANDEM_CLI_PATH="$<TARGET_FILE:tandem_cli>")
      # One precompiled header of what every test includes, built once and shared: it takes a
      # third off the compile time of a test source (checked_plan_test.cpp: 8.7 s against 5.5 s
      # of CPU at -O3).
      if(NOT TANDEM_TEST_PCH_OWNER)
        target_precompile_headers(test_${module}_objects PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
                                  <nlohmann/json.hpp> <string> <vector> <memory> <functional>)
        set(TANDEM_TEST_PCH_OWNER test_${module}_objects)
      else()
        target_precompile_headers(test_${module}_objects REUSE_FROM ${TANDEM_TEST_PCH_OWNER})
      endif()

      # A folder's sources compile as one or two unity sources (CMakeLists.txt, TANDEM_UNITY_BUILD):
      # their file-local names must differ within the folder.
      set_target_properties(test_${module}_objects PROPERTIES UNITY_BUILD ${TANDEM_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)

      tandem_add_test_program(${module} test_${module} tandem::tandem tandem_cli)
      gtest_discover_tests(test_${module} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
      if(TANDEM_SANITIZED_TESTS)
        tandem_add_test_program(${module} test_${module}_sanitized tandem_sanitized tandem_cli_sanitized EXCLUDE_FROM_ALL)
        add_dependencies(sanitized test_${module}_sanitized)
        gtest_discover_tests(test_${module}_sanitized TEST_PREFIX "sanitized.${module}." DISCOVERY_TIMEOUT 120
                             PROPERTIES TIMEOUT 900 LABELS sanitized
                                        ENVIRONMENT "TANDEM_TEST_CLI=$<TARGET_FILE:tandem_cli_sanitized>")
      endif()
    endif()
  endif()
endforeach()
