# Tests of the training app (src/serve): the session, the HTTP API, the program, and a load test.
fido_test(serve_training_session_test training_session_test.cpp)
target_link_libraries(serve_training_session_test PRIVATE fido::serve)

fido_test(serve_http_api_test http_api_test.cpp)
target_link_libraries(serve_http_api_test PRIVATE fido::serve nlohmann_json::nlohmann_json
                      PkgConfig::HTTPLIB)
