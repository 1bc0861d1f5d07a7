# Every test file is a GoogleTest suite registered with CTest (gtest_discover_tests).
function(wheelwear_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} wheelwear_test_data GTest::gtest GTest::gtest_main
    GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  wheelwear_project_target(${name})
  target_compile_definitions(${name} PRIVATE WHEELWEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(integration)

# sim/ is the physics: it must not include gRPC, protobuf or SQLite headers (README, Layout).
add_test(NAME layering.sim_has_no_service_headers
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering.cmake)

# A clone alone builds and tests: nothing in it refers to a folder outside the repository.
add_test(NAME layering.repository_stands_alone
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/standalone.cmake)
