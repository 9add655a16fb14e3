# Fuzzing of what Fido reads from outside (model files, HTTP requests) with libFuzzer,
# AddressSanitizer and UndefinedBehaviorSanitizer, built by Debian's clang 14. A project of its
# own, so that the main build never needs clang; fuzz/run.sh installs, builds and runs it:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build-fuzz -j 2
#   build-fuzz/control_system_model build-fuzz/corpus/control_system_model fuzz/corpus/control_system_model
#
# Adding a target takes a source that defines FIDO_FUZZ_TARGET(name) (fuzz_target.h), one
# fido_fuzz_target() line below, and seed inputs in fuzz/corpus/<name>/. Every input that once
# failed goes in fuzz/regressions/<name>/, which a unit test of the ordinary build runs
# (tests/persist/model_fuzz_regression_test.cpp shows how).
cmake_minimum_required(VERSION 3.21)
project(fido_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# The library and everything else is instrumented for coverage and checked by the sanitizers;
# only the fuzz targets link libFuzzer's main().
add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)

set(fido_root ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(FIDO_BUILD_TOOLS ON)  # fido::serve, for the HTTP target
add_subdirectory(${fido_root} fido)

# build-fuzz/fuzz_targets.txt lists every target, for fuzz/run.sh; written once this file is read.
function(fido_write_fuzz_target_list)
  get_property(targets GLOBAL PROPERTY fido_fuzz_targets)
  list(JOIN targets "\n" targets)
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "${targets}\n")
endfunction()
cmake_language(DEFER CALL fido_write_fuzz_target_list)

# fido_fuzz_target(NAME SOURCE [LIBRARY...]): the libFuzzer program NAME, from SOURCE, linked with
# fido::fido and the LIBRARYs. fuzz/run.sh runs every one, seeded from fuzz/corpus/NAME/.
function(fido_fuzz_target name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE fido::fido ${ARGN})
  target_include_directories(${name} PRIVATE ${fido_root}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY fido_fuzz_targets ${name})
endfunction()

fido_fuzz_target(control_system_model control_system_model.cpp)
fido_fuzz_target(discrete_q_learner_model discrete_q_learner_model.cpp)
fido_fuzz_target(kernel_q_learner_model kernel_q_learner_model.cpp)
# fido serve's request handling: body JSON -> command, and whole requests through its parser.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
fido_fuzz_target(http_request http_request.cpp fido::serve Boost::headers nlohmann_json::nlohmann_json)
fido_fuzz_target(robot_line robot_line.cpp fido::serve)

# Writes the seed corpora of the model targets (fuzz/corpus/); not a fuzz target.
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE fido::fido)

