cmake_minimum_required(VERSION 3.22)
project(tandem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TANDEM_BUILD_TESTS "Build the test suite" ON)
option(TANDEM_BUILD_BENCHMARKS "Build the Google Benchmark programs and the diagnostics of tools/diagnose" ON)
option(TANDEM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TANDEM_SANITIZED_TESTS
       "Also define the target `sanitized`: the test programs' objects linked against a sanitized build of the library" OFF)
option(TANDEM_UNITY_BUILD "Compile the library and the tool as unity sources (half the compile time)" ON)

# UBSan checks left out of sanitized builds (comma list; empty: every check). tools/test-all.sh
# leaves out alignment, null and pointer-overflow: they instrument every pointer use in Eigen's
# inlined code and double the compile time of the numeric sources (error_measure.cpp: 33 s
# against 15.7 s of CPU at -O1), while null dereferences still stop under ASan (SEGV with a
# stack) and x86-64 forgives misaligned loads.
set(TANDEM_SANITIZE_SKIP "" CACHE STRING "UBSan checks not instrumented in sanitized builds (e.g. alignment,null)")
set(TANDEM_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
if(TANDEM_SANITIZE_SKIP)
  list(APPEND TANDEM_SANITIZER_FLAGS -fno-sanitize=${TANDEM_SANITIZE_SKIP})
endif()
if(TANDEM_SANITIZE)
  add_compile_options(${TANDEM_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)                 # header-only: odeint
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fcl 0.7 REQUIRED)                    # links ccd, Eigen, octomap
find_package(octomap REQUIRED)
find_package(assimp REQUIRED)
find_package(dynamicEDT3D REQUIRED)              # the static distance field (libdynamicedt3d-dev)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)  # coinor-libclp-dev: the LPs of timing: optimal
find_package(OpenSSL REQUIRED)                    # the service's token comparison (CRYPTO_memcmp, SHA-256)
# cpp-httplib (Debian's libcpp-httplib-dev) ships a compiled library and no CMake config.
find_path(HTTPLIB_INCLUDE_DIR httplib.h REQUIRED)
find_library(HTTPLIB_LIBRARY NAMES cpp-httplib REQUIRED)
find_package(ompl 1.5 REQUIRED)                   # routes: RRT-Connect in SE(2)
# OMPL_LIBRARIES also names the development links of Boost.Serialization and ODE, which OMPL's
# shared library already pulls in and Debian's libompl-dev does not install: link libompl alone.
find_library(OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
# OpenCV's exact distance transform for the route footprint fields; Debian's
# libopencv-imgproc-dev ships no CMake config (only libopencv-dev does).
find_path(OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE_LIBRARY NAMES opencv_core REQUIRED)
find_library(OPENCV_IMGPROC_LIBRARY NAMES opencv_imgproc REQUIRED)

# ---- library ---------------------------------------------------------------
file(GLOB_RECURSE TANDEM_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER TANDEM_LIB_SOURCES EXCLUDE REGEX ".*/src/cli/.*")
# The library's target set-up, for `tandem` and its sanitized twin.
function(tandem_add_library target)
  add_library(${target} ${ARGN} ${TANDEM_LIB_SOURCES})
  target_include_directories(${target}
    PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${OCTOMAP_INCLUDE_DIRS} ${DYNAMICEDT3D_INCLUDE_DIRS})
  target_include_directories(${target} SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS} ${OPENCV_INCLUDE_DIR})  # their headers warn under C++20
  target_link_libraries(${target}
    PUBLIC  Eigen3::Eigen
    PRIVATE Boost::boost yaml-cpp nlohmann_json::nlohmann_json fcl ${OCTOMAP_LIBRARIES} assimp::assimp dynamicedt3d
            ${HTTPLIB_LIBRARY} OpenSSL::Crypto Threads::Threads PkgConfig::CLP ${OMPL_LIBRARY} ${OPENCV_IMGPROC_LIBRARY}
            ${OPENCV_CORE_LIBRARY})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${TANDEM_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 12)
endfunction()

tandem_add_library(tandem)
add_library(tandem::tandem ALIAS tandem)
# tandem/version.hpp, generated from the project version.
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/tandem/version.hpp @ONLY)

# The sanitizer stage of tools/test-all.sh: the library again, instrumented (ASan + UBSan at -O1
# with line tables), and the test programs' and the tool's objects of this build linked against
# it (tests/CMakeLists.txt), so the tests are compiled once for both stages. Eigen's own aligned
# allocation is switched off under ASan (Memory.h tests __SANITIZE_ADDRESS__); the uninstrumented
# test objects use glibc's aligned malloc, so the sanitized library must too, or a matrix made on
# one side and freed on the other is "free on address not malloc()-ed".
if(TANDEM_SANITIZED_TESTS)
  tandem_add_library(tandem_sanitized EXCLUDE_FROM_ALL)
  target_compile_options(tandem_sanitized PRIVATE ${TANDEM_SANITIZER_FLAGS} -O1 -g1)
  target_compile_definitions(tandem_sanitized PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  target_link_options(tandem_sanitized INTERFACE -fsanitize=address,undefined)
  add_custom_target(sanitized)
endif()

# ---- command-line tool -----------------------------------------------------
file(GLOB TANDEM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_library(tandem_cli_objects OBJECT ${TANDEM_CLI_SOURCES})
target_include_directories(tandem_cli_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_cli_objects PRIVATE tandem::tandem CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(tandem_cli_objects PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(tandem_cli_objects PROPERTIES UNITY_BUILD ${TANDEM_UNITY_BUILD})
add_executable(tandem_cli $<TARGET_OBJECTS:tandem_cli_objects>)
set_target_properties(tandem_cli PROPERTIES OUTPUT_NAME tandem)
target_link_libraries(tandem_cli PRIVATE tandem::tandem)
if(TANDEM_SANITIZED_TESTS)
  # The sanitized tests run this one (tests/support/cli_path.hpp, TANDEM_TEST_CLI).
  add_executable(tandem_cli_sanitized EXCLUDE_FROM_ALL $<TARGET_OBJECTS:tandem_cli_objects>)
  set_target_properties(tandem_cli_sanitized PROPERTIES OUTPUT_NAME tandem-sanitized)
  target_link_libraries(tandem_cli_sanitized PRIVATE tandem_sanitized)
  add_dependencies(sanitized tandem_cli_sanitized)
endif()

# ---- install and export: find_package(tandem) from an installed prefix -------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
target_include_directories(tandem PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS tandem EXPORT tandemTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS tandem_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/tandem ${CMAKE_CURRENT_BINARY_DIR}/include/tandem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(TANDEM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tandem)
install(EXPORT tandemTargets NAMESPACE tandem:: DESTINATION ${TANDEM_CMAKE_DIR})
configure_package_config_file(cmake/tandemConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/tandemConfig.cmake
                              INSTALL_DESTINATION ${TANDEM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tandemConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tandemConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/tandemConfigVersion.cmake
        DESTINATION ${TANDEM_CMAKE_DIR})

# ---- tests, examples and benchmarks ------------------------------------------
option(TANDEM_BUILD_EXAMPLES "Build the examples (run by the test suite)" ON)
if(TANDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TANDEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TANDEM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tools/bench)
  add_subdirectory(tools/diagnose)
endif()
