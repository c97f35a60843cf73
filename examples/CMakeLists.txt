# The examples: short programs on tandem's public API (include/tandem), built with the library
# and run by the test suite. examples/consumer is a project of its own that uses an installed
# tandem through find_package (tests: install.consumer).

foreach(example 01_plan_scene 02_collision_clearance)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE tandem::tandem)
  target_compile_options(${example} PRIVATE -Wall -Wextra -Wpedantic)
endforeach()

if(TANDEM_BUILD_TESTS)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/out)
  add_test(NAME examples.01_plan_scene
           COMMAND 01_plan_scene ${PROJECT_SOURCE_DIR}/scenes/paper-case1.yaml ${out}/01)
  add_test(NAME examples.02_collision_clearance
           COMMAND 02_collision_clearance ${PROJECT_SOURCE_DIR}/scenes/paper-case1.yaml ${out}/02)
  set_tests_properties(examples.01_plan_scene PROPERTIES PASS_REGULAR_EXPRESSION "paper-case1: converged")
  set_tests_properties(examples.02_collision_clearance PROPERTIES PASS_REGULAR_EXPRESSION "0 samples below delta")

  # Install into a staging prefix, check what it ships, build examples/consumer against it and run it.
  if(TANDEM_SANITIZE)
    set(consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
  endif()
  add_test(NAME install.consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test -DCXX=${CMAKE_CXX_COMPILER}
                   "-DFLAGS=${consumer_flags}" -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/install_test.cmake)
  set_tests_properties(install.consumer PROPERTIES TIMEOUT 600)
endif()
