# What tests share: the reference data of tests/data/ behind one helper.
add_library(wheelwear_test_data STATIC test_data.cc)
target_include_directories(wheelwear_test_data PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(wheelwear_test_data PRIVATE
  WHEELWEAR_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
wheelwear_project_target(wheelwear_test_data)
