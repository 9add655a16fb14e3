find_package(GTest REQUIRED)
include(GoogleTest)

# fido_test(NAME SOURCES... [LABELS label...]): one GoogleTest executable registered with CTest.
function(fido_test name)
  cmake_parse_arguments(ARG "" "" "LABELS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE fido::fido GTest::gtest GTest::gtest_main)
  # Tests may reach internals (src/) to check the pieces one by one.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  fido_set_warnings(${name})
  # Under an emulator (cross builds: CMAKE_CROSSCOMPILING_EMULATOR) child processes need it too,
  # and time limits meant for native speed are scaled (qemu-arm is about 20x slower).
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
    target_compile_definitions(${name} PRIVATE "FIDO_TEST_EMULATOR=\"${emulator} \""
                                               FIDO_TEST_TIME_SCALE=20)
  endif()
  if(ARG_LABELS)
    gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# Each folder lists its own tests.
set(fido_test_dirs nn persist rl sim api install)
if(TARGET fido_bench)
  list(APPEND fido_test_dirs bench)
endif()
if(TARGET fido_serve)
  list(APPEND fido_test_dirs serve)
endif()
if(TARGET fido_python)
  list(APPEND fido_test_dirs python)
endif()
foreach(dir ${fido_test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
