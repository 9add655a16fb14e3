fido_test(model_format_test model_format_test.cpp)
fido_test(byte_io_test byte_io_test.cpp)
fido_test(archive_test archive_test.cpp)
fido_test(model_fixtures_test model_fixtures_test.cpp)
target_compile_definitions(model_fixtures_test PRIVATE "FIDO_TEST_DATA_DIR=\"${PROJECT_SOURCE_DIR}/tests/data\"")

# Writes the model fixtures of the current format version (tests/data/models/); not a test. Run
# once per format version: build-dir/tests/persist/make_model_fixtures tests/data/models
add_executable(make_model_fixtures make_model_fixtures.cpp)
target_link_libraries(make_model_fixtures PRIVATE fido::fido)
target_include_directories(make_model_fixtures PRIVATE ${PROJECT_SOURCE_DIR}/src)
fido_set_warnings(make_model_fixtures)

# The model fuzz targets (fuzz/), run over their seeds and past findings in the ordinary build.
fido_test(model_fuzz_regression_test model_fuzz_regression_test.cpp
          ${PROJECT_SOURCE_DIR}/fuzz/control_system_model.cpp
          ${PROJECT_SOURCE_DIR}/fuzz/discrete_q_learner_model.cpp
          ${PROJECT_SOURCE_DIR}/fuzz/kernel_q_learner_model.cpp)
target_include_directories(model_fuzz_regression_test PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
target_compile_definitions(model_fuzz_regression_test PRIVATE FIDO_FUZZ_REGRESSION
                           "FIDO_FUZZ_DIR=\"${PROJECT_SOURCE_DIR}/fuzz\""
                           "FIDO_TEST_DATA_DIR=\"${PROJECT_SOURCE_DIR}/tests/data\"")
