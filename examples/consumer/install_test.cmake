# The install test (ctest: install.consumer), run as `cmake -P` with BUILD_DIR (a built tandem
# tree), SOURCE_DIR, WORK_DIR, CXX and FLAGS (extra compiler and linker flags, e.g. sanitizers):
# installs BUILD_DIR into WORK_DIR/prefix, checks that the installed headers include nothing
# but tandem, Eigen and the standard library, configures and builds examples/consumer against
# the prefix with find_package(tandem), and runs its program on scenes/paper-case1.yaml.

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${command}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

foreach(file include/tandem/version.hpp include/tandem/io/scene.hpp lib/cmake/tandem/tandemConfig.cmake
             lib/cmake/tandem/tandemConfigVersion.cmake lib/cmake/tandem/tandemTargets.cmake bin/tandem)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install has no ${file}")
  endif()
endforeach()

file(GLOB_RECURSE headers ${prefix}/include/tandem/*.hpp)
foreach(header ${headers})
  file(STRINGS ${header} includes REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${includes})
    if(NOT line MATCHES "^#include <(tandem|Eigen)/[A-Za-z0-9_/]+(\\.hpp)?>" AND NOT line MATCHES "^#include <[a-z_]+>$")
      message(FATAL_ERROR "${header}: includes more than tandem, Eigen and the standard library: ${line}")
    endif()
  endforeach()
endforeach()

run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Debug
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_CXX_FLAGS=${FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)
run(${WORK_DIR}/build/plan_scene ${SOURCE_DIR}/scenes/paper-case1.yaml ${WORK_DIR}/out)
if(NOT run_output MATCHES "paper-case1: converged" OR NOT EXISTS ${WORK_DIR}/out/trajectory.csv)
  message(FATAL_ERROR "the consumer's plan did not converge or wrote no trajectory:\n${run_output}")
endif()
message(STATUS "installed, built against ${prefix} and ran: ${run_output}")
