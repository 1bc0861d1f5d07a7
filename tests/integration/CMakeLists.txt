add_library(wheelwear_test_process STATIC process.cc)
target_include_directories(wheelwear_test_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wheelwear_test_process PUBLIC wheelwear_base nlohmann_json::nlohmann_json)
wheelwear_project_target(wheelwear_test_process)

wheelwear_add_test(daemon_test SOURCES daemon_test.cc
  LIBS wheelwear_test_process wheelwear_client wheelwear_proto wheelwear_storage SQLite::SQLite3
    nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(daemon_test PRIVATE
  WHEELWEARD_BINARY="$<TARGET_FILE:wheelweard>" WHEELWEAR_BINARY="$<TARGET_FILE:wheelwear>")
add_dependencies(daemon_test wheelweard wheelwear)

wheelwear_add_test(cli_contact_test SOURCES cli_contact_test.cc
  LIBS wheelwear_test_process nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(cli_contact_test PRIVATE WHEELWEAR_BINARY="$<TARGET_FILE:wheelwear>")
add_dependencies(cli_contact_test wheelwear)

wheelwear_add_test(cli_geometry_test SOURCES cli_geometry_test.cc
  LIBS wheelwear_test_process nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(cli_geometry_test PRIVATE WHEELWEAR_BINARY="$<TARGET_FILE:wheelwear>")
add_dependencies(cli_geometry_test wheelwear)

wheelwear_add_test(cli_run_test SOURCES cli_run_test.cc
  LIBS wheelwear_test_process nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(cli_run_test PRIVATE WHEELWEAR_BINARY="$<TARGET_FILE:wheelwear>")
add_dependencies(cli_run_test wheelwear)

wheelwear_add_test(jobs_test SOURCES jobs_test.cc
  LIBS wheelwear_test_process wheelwear_proto wheelwear_api SQLite::SQLite3
    nlohmann_json::nlohmann_json
  LABELS integration)
target_compile_definitions(jobs_test PRIVATE
  WHEELWEARD_BINARY="$<TARGET_FILE:wheelweard>" WHEELWEAR_BINARY="$<TARGET_FILE:wheelwear>")
add_dependencies(jobs_test wheelweard wheelwear)

# Jobs and sweeps on a real one-node Slurm (deploy/slurm/local-cluster.sh), brought up once by a
# CTest fixture and shared by the Slurm tests, which run one at a time.
set(WHEELWEAR_SLURM_TEST_STATE ${CMAKE_CURRENT_BINARY_DIR}/slurm-test-state)
add_test(NAME slurm.cluster_up COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm-fixture.sh up)
add_test(NAME slurm.cluster_down COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm-fixture.sh down)
set_tests_properties(slurm.cluster_up PROPERTIES FIXTURES_SETUP slurm TIMEOUT 300
  ENVIRONMENT WHEELWEAR_SLURM_TEST_STATE=${WHEELWEAR_SLURM_TEST_STATE})
set_tests_properties(slurm.cluster_down PROPERTIES FIXTURES_CLEANUP slurm
  ENVIRONMENT WHEELWEAR_SLURM_TEST_STATE=${WHEELWEAR_SLURM_TEST_STATE})
add_executable(slurm_test slurm_test.cc)
target_link_libraries(slurm_test PRIVATE wheelwear_test_process nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main GTest::gmock)
target_include_directories(slurm_test PRIVATE ${PROJECT_SOURCE_DIR})
wheelwear_project_target(slurm_test)
target_compile_definitions(slurm_test PRIVATE
  WHEELWEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WHEELWEARD_BINARY="$<TARGET_FILE:wheelweard>" WHEELWEAR_BINARY="$<TARGET_FILE:wheelwear>"
  WHEELWEAR_SLURM_TEST_STATE="${WHEELWEAR_SLURM_TEST_STATE}")
add_dependencies(slurm_test wheelweard wheelwear)
gtest_discover_tests(slurm_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS slurm FIXTURES_REQUIRED slurm RESOURCE_LOCK slurm
    ENVIRONMENT WHEELWEAR_SLURM_TEST_STATE=${WHEELWEAR_SLURM_TEST_STATE})

wheelwear_add_test(sweep_test SOURCES sweep_test.cc
  LIBS wheelwear_test_process nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(sweep_test PRIVATE
  WHEELWEARD_BINARY="$<TARGET_FILE:wheelweard>" WHEELWEAR_BINARY="$<TARGET_FILE:wheelwear>")
add_dependencies(sweep_test wheelweard wheelwear)

wheelwear_add_test(security_test SOURCES security_test.cc
  LIBS wheelwear_test_process wheelwear_proto nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(security_test PRIVATE
  WHEELWEARD_BINARY="$<TARGET_FILE:wheelweard>" WHEELWEAR_BINARY="$<TARGET_FILE:wheelwear>")
add_dependencies(security_test wheelweard wheelwear)

wheelwear_add_test(limits_test SOURCES limits_test.cc
  LIBS wheelwear_test_process nlohmann_json::nlohmann_json LABELS integration)
target_compile_definitions(limits_test PRIVATE
  WHEELWEARD_BINARY="$<TARGET_FILE:wheelweard>" WHEELWEAR_BINARY="$<TARGET_FILE:wheelwear>")
add_dependencies(limits_test wheelweard wheelwear)
