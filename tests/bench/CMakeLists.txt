# Tests of the benchmark runner (src/bench) and the `fido` command line (src/cli), with fake tasks.
fido_test(bench_run_test run_test.cpp)
fido_test(bench_statistics_test statistics_test.cpp)
fido_test(bench_bench_test bench_test.cpp)
fido_test(bench_report_test report_test.cpp)
fido_test(bench_retraining_test retraining_test.cpp)
fido_test(bench_live_test live_test.cpp)
foreach(t bench_run_test bench_statistics_test bench_bench_test bench_report_test
          bench_retraining_test bench_live_test)
  target_link_libraries(${t} PRIVATE fido::bench nlohmann_json::nlohmann_json)
endforeach()

# The CLI with fake tasks, as a library call and as a process.
add_executable(fido_cli_fake fake_cli_main.cpp)
target_include_directories(fido_cli_fake PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(fido_cli_fake PRIVATE fido_cli_lib)
fido_set_warnings(fido_cli_fake)

fido_test(bench_cli_test cli_test.cpp)
target_link_libraries(bench_cli_test PRIVATE fido_cli_lib fido::bench nlohmann_json::nlohmann_json)
add_dependencies(bench_cli_test fido_cli_fake)
target_compile_definitions(bench_cli_test PRIVATE FIDO_CLI_FAKE_PATH="$<TARGET_FILE:fido_cli_fake>")

# The real program, once the simulated tasks (fido::sim) exist.
if(TARGET fido_cli)
  fido_test(bench_program_test program_test.cpp)
  add_dependencies(bench_program_test fido_cli)
  target_compile_definitions(bench_program_test PRIVATE FIDO_CLI_PATH="$<TARGET_FILE:fido_cli>")
endif()
# The kernel learner on the simulated tasks, by the benchmark's protocol.
fido_test(kernel_learning_test kernel_learning_test.cpp LABELS learning)
target_link_libraries(kernel_learning_test PRIVATE fido::bench fido::sim)
