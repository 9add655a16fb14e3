# Tests of the training app (src/serve): the session, the HTTP API, the program, and a load test.
fido_test(serve_robot_protocol_test robot_protocol_test.cpp)
target_link_libraries(serve_robot_protocol_test PRIVATE fido::serve)
# Real robots over the protocol's transports, against tests/robots/bad_robot.py (python3).
fido_test(serve_protocol_robot_test protocol_robot_test.cpp)
target_link_libraries(serve_protocol_robot_test PRIVATE fido::serve)
target_compile_definitions(serve_protocol_robot_test PRIVATE FIDO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# STOP never waits (issue 20): the session against tests/robots/bad_robot.py in every state.
fido_test(serve_stop_latency_test stop_latency_test.cpp)
target_link_libraries(serve_stop_latency_test PRIVATE fido::serve)
target_compile_definitions(serve_stop_latency_test PRIVATE FIDO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fido_test(serve_training_session_test training_session_test.cpp)
target_link_libraries(serve_training_session_test PRIVATE fido::serve)

fido_test(serve_api_request_test api_request_test.cpp)
target_link_libraries(serve_api_request_test PRIVATE fido::serve)

# The HTTP request fuzz target (fuzz/http_request.cpp) over its seeds and past findings.
fido_test(serve_http_request_fuzz_regression_test http_request_fuzz_regression_test.cpp
          ${PROJECT_SOURCE_DIR}/fuzz/http_request.cpp)
target_link_libraries(serve_http_request_fuzz_regression_test PRIVATE fido::serve Boost::headers
                      nlohmann_json::nlohmann_json)
target_include_directories(serve_http_request_fuzz_regression_test PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
target_compile_definitions(serve_http_request_fuzz_regression_test PRIVATE FIDO_FUZZ_REGRESSION
                           "FIDO_FUZZ_DIR=\"${PROJECT_SOURCE_DIR}/fuzz\"")

# The robot protocol's fuzz target (fuzz/robot_line.cpp) over its seeds and past findings.
fido_test(serve_robot_line_fuzz_regression_test robot_line_fuzz_regression_test.cpp
          ${PROJECT_SOURCE_DIR}/fuzz/robot_line.cpp)
target_link_libraries(serve_robot_line_fuzz_regression_test PRIVATE fido::serve)
target_include_directories(serve_robot_line_fuzz_regression_test PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
target_compile_definitions(serve_robot_line_fuzz_regression_test PRIVATE FIDO_FUZZ_REGRESSION
                           "FIDO_FUZZ_DIR=\"${PROJECT_SOURCE_DIR}/fuzz\"")

fido_test(serve_http_api_test http_api_test.cpp)
target_link_libraries(serve_http_api_test PRIVATE fido::serve nlohmann_json::nlohmann_json
                      PkgConfig::HTTPLIB)

# The program itself, as a child process.
if(TARGET fido_cli)
  fido_test(serve_program_test serve_program_test.cpp)
  target_link_libraries(serve_program_test PRIVATE nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)
  add_dependencies(serve_program_test fido_cli)
  target_compile_definitions(serve_program_test PRIVATE FIDO_CLI_PATH="$<TARGET_FILE:fido_cli>")

  # Crash safety (issue 14): SIGKILL while saving, 100 times; a full disk (RLIMIT_FSIZE).
  fido_test(serve_crash_safety_test crash_safety_test.cpp)
  target_link_libraries(serve_crash_safety_test PRIVATE nlohmann_json::nlohmann_json
                        PkgConfig::HTTPLIB)
  add_dependencies(serve_crash_safety_test fido_cli)
  target_compile_definitions(serve_crash_safety_test PRIVATE FIDO_CLI_PATH="$<TARGET_FILE:fido_cli>")
endif()

  # Real robots through the program: faults, reconnects, the robot's watchdog.
  fido_test(serve_real_robot_program_test real_robot_program_test.cpp)
  target_link_libraries(serve_real_robot_program_test PRIVATE nlohmann_json::nlohmann_json
                        PkgConfig::HTTPLIB)
  add_dependencies(serve_real_robot_program_test fido_cli)
  target_compile_definitions(serve_real_robot_program_test PRIVATE
                             FIDO_CLI_PATH="$<TARGET_FILE:fido_cli>" FIDO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # The example robots (examples/robots/) by themselves, and the line robot trained end to end
  # through `fido serve --robot exec:` by rewards over the HTTP API.
  add_test(NAME robots_examples_test
           COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/robots/test_examples.py)
  set_tests_properties(robots_examples_test PROPERTIES TIMEOUT 120)
  add_test(NAME robots_train_line_robot_test
           COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/robots/train_line_robot.py
                   $<TARGET_FILE:fido_cli>)
  # It runs fido serve and a robot process for 16 seeds in turn (about 75 s) and keeps a core busy;
  # the live test and the browser test check timing (the live pace's rate; the page's frame rate,
  # bars within 3 s), so the three take the lock `robot_servers` and never run beside each other. (A
  # browser test run at 768ab5d timed out on the bars while this test ran beside it.)
  set_tests_properties(robots_train_line_robot_test PROPERTIES LABELS learning TIMEOUT 300
                       RESOURCE_LOCK robot_servers)
  # The same robot at the live pace (--pace live, 10 Hz, credit rule mixture): rewards posted late,
  # now and then, as a person gives them, teach it to follow the line (issue 20). About 115 s: four
  # seeds train at once for 100 s each.
  add_test(NAME robots_train_live_line_robot_test
           COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/robots/train_live_line_robot.py
                   $<TARGET_FILE:fido_cli>)
  set_tests_properties(robots_train_live_line_robot_test PROPERTIES LABELS learning TIMEOUT 300
                       RESOURCE_LOCK robot_servers)

# The load test measures latency, so it runs alone (RUN_SERIAL) and not under the sanitizers.
add_executable(serve_load_test load_test.cpp)
target_link_libraries(serve_load_test PRIVATE fido::serve fido::bench PkgConfig::HTTPLIB GTest::gtest
                      GTest::gtest_main)
target_include_directories(serve_load_test PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
fido_set_warnings(serve_load_test)
add_test(NAME serve_load_test COMMAND serve_load_test)
set_tests_properties(serve_load_test PROPERTIES LABELS load RUN_SERIAL TRUE TIMEOUT 120)

fido_test(serve_human_training_test human_training_test.cpp LABELS learning)
target_link_libraries(serve_human_training_test PRIVATE fido::sim)

# The training page in a real browser (tests/browser: Debian chromium driven by playwright-core,
# installed by scripts/bootstrap.sh). Screenshots are kept in the build folder.
if(TARGET fido_cli)
  add_test(NAME serve_browser_test
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/browser/run.sh $<TARGET_FILE:fido_cli>)
  set_tests_properties(serve_browser_test PROPERTIES LABELS browser TIMEOUT 300 RESOURCE_LOCK robot_servers
                       ENVIRONMENT "FIDO_ARTIFACTS=${PROJECT_BINARY_DIR}/browser-artifacts")
endif()

# STOP under attack (issue 14): the token holder's STOP and status under four attacks, with 5
# honest clients. It measures latency, so like the load test it runs alone and unsanitized.
add_executable(serve_stop_under_attack_test stop_under_attack_test.cpp)
target_link_libraries(serve_stop_under_attack_test PRIVATE fido::serve fido::bench PkgConfig::HTTPLIB
                      GTest::gtest GTest::gtest_main)
target_include_directories(serve_stop_under_attack_test PRIVATE ${PROJECT_SOURCE_DIR}/src
                           ${PROJECT_SOURCE_DIR}/tests)
fido_set_warnings(serve_stop_under_attack_test)
add_test(NAME serve_stop_under_attack_test COMMAND serve_stop_under_attack_test)
set_tests_properties(serve_stop_under_attack_test PROPERTIES LABELS load RUN_SERIAL TRUE TIMEOUT 300)
