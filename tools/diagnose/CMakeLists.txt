# Developer diagnostics: programs that look inside a plan (not installed, not part of the suite).
file(GLOB TANDEM_DIAGNOSE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${TANDEM_DIAGNOSE_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE tandem::tandem)
endforeach()
