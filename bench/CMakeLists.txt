# Benchmarks (Google Benchmark); built with -DWHEELWEAR_BUILD_BENCH=ON, run on purpose:
#   ./build/bench/contact_bench
add_executable(contact_bench contact_bench.cc)
target_link_libraries(contact_bench PRIVATE wheelwear_sim wheelwear_api benchmark::benchmark
  benchmark::benchmark_main)
wheelwear_project_target(contact_bench)

# Not a timing: FASTSIM's errors against the exact theory, and the reference table's generator.
add_executable(contact_accuracy contact_accuracy.cc)
target_link_libraries(contact_accuracy PRIVATE wheelwear_sim)
wheelwear_project_target(contact_accuracy)

add_executable(geometry_bench geometry_bench.cc)
target_link_libraries(geometry_bench PRIVATE wheelwear_sim benchmark::benchmark benchmark::benchmark_main)
wheelwear_project_target(geometry_bench)

add_executable(dynamics_bench dynamics_bench.cc)
target_link_libraries(dynamics_bench PRIVATE wheelwear_sim benchmark::benchmark benchmark::benchmark_main)
wheelwear_project_target(dynamics_bench)

add_executable(case_bench case_bench.cc)
target_link_libraries(case_bench PRIVATE wheelwear_api benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(case_bench PRIVATE WHEELWEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wheelwear_project_target(case_bench)

add_executable(storage_bench storage_bench.cc)
target_link_libraries(storage_bench PRIVATE wheelwear_storage benchmark::benchmark benchmark::benchmark_main)
wheelwear_project_target(storage_bench)

add_executable(daemon_bench daemon_bench.cc)
target_link_libraries(daemon_bench PRIVATE wheelwear_server benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(daemon_bench PRIVATE WHEELWEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wheelwear_project_target(daemon_bench)

add_executable(executor_bench executor_bench.cc)
target_link_libraries(executor_bench PRIVATE wheelwear_server benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(executor_bench PRIVATE WHEELWEARD_BINARY="$<TARGET_FILE:wheelweard>")
add_dependencies(executor_bench wheelweard)
wheelwear_project_target(executor_bench)

add_executable(wear_storage_bench wear_storage_bench.cc)
target_link_libraries(wear_storage_bench PRIVATE wheelwear_server SQLite::SQLite3
  benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(wear_storage_bench PRIVATE WHEELWEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wheelwear_project_target(wear_storage_bench)
