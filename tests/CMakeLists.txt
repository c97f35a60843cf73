find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per module folder (tests/<module>/*.cpp); a folder added by a
# new module is picked up without editing this file.
file(GLOB TANDEM_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TANDEM_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND NOT ${dir} MATCHES "/data$")
    get_filename_component(module ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources)
      add_executable(test_${module} ${sources})
      target_include_directories(test_${module} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests
                                 ${OCTOMAP_INCLUDE_DIRS})
      target_link_libraries(test_${module} PRIVATE tandem::tandem GTest::gtest_main
                            fcl ${OCTOMAP_LIBRARIES} assimp::assimp yaml-cpp nlohmann_json::nlohmann_json)
      target_compile_definitions(test_${module} PRIVATE
        TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        TANDEM_CLI_PATH="$<TARGET_FILE:tandem_cli>")
      add_dependencies(test_${module} tandem_cli)
      # One precompiled header of what every test includes, built once and shared: it takes a
      # third off the compile time of a test source (checked_plan_test.cpp: 8.7 s against 5.5 s
      # of CPU at -O3).
      if(NOT TANDEM_TEST_PCH_OWNER)
        target_precompile_headers(test_${module} PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
                                  <nlohmann/json.hpp> <string> <vector> <memory> <functional>)
        set(TANDEM_TEST_PCH_OWNER test_${module})
      else()
        target_precompile_headers(test_${module} REUSE_FROM ${TANDEM_TEST_PCH_OWNER})
      endif()
      gtest_discover_tests(test_${module} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()

# The report's screenshot checks decode PNG (Debian: libpng-dev).
if(TARGET test_report)
  find_package(PNG REQUIRED)
  target_link_libraries(test_report PRIVATE PNG::PNG)
endif()
