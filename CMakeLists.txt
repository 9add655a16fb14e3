cmake_minimum_required(VERSION 3.21)
project(fido VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Fido: a universal robot control system trained by reinforcement")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# A bare-metal board (folder boards/<name>): builds the library for it with the board's defaults
# (float scalar, no file system) and its firmware examples, without tests or tools.
set(FIDO_BOARD "" CACHE STRING "Bare-metal board to build for (boards/<name>), or empty for a host")
if(FIDO_BOARD)
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/boards/${FIDO_BOARD}/CMakeLists.txt)
    message(FATAL_ERROR "FIDO_BOARD: no folder boards/${FIDO_BOARD}")
  endif()
  set(fido_host_default OFF)
  set(fido_scalar_default float)
  set(fido_filesystem_default OFF)
  set(fido_host_pic OFF)
else()
  set(fido_host_default ${PROJECT_IS_TOP_LEVEL})
  set(fido_scalar_default double)
  set(fido_filesystem_default ON)
  set(fido_host_pic ON)
endif()

option(FIDO_BUILD_TESTS "Build the unit tests" ${fido_host_default})
option(FIDO_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ${fido_host_default})
option(FIDO_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(FIDO_BUILD_TOOLS "Build fido::bench and the fido program (needs CLI11 and nlohmann-json)"
       ${fido_host_default})
# The training app needs Boost and libqrencode (its tests cpp-httplib), which Debian ships for the
# host only: a cross build (ARMv6) builds the fido program without `fido serve`.
if(CMAKE_CROSSCOMPILING)
  set(fido_serve_default OFF)
else()
  set(fido_serve_default ON)
endif()
option(FIDO_BUILD_SERVE "Build fido::serve and `fido serve` (needs Boost and libqrencode)"
       ${fido_serve_default})
# The Python package `fido` (src/python): pybind11, Python 3 and NumPy from the interpreter in
# Python3_EXECUTABLE; scripts/bootstrap.sh turns it on.
option(FIDO_BUILD_PYTHON "Build the Python package fido (needs pybind11 and Python 3 with NumPy)" OFF)
option(FIDO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FIDO_WERROR "Treat warnings as errors" OFF)
option(FIDO_WITH_FILESYSTEM "Build save(path)/load(path); OFF for boards without a file system"
       ${fido_filesystem_default})
set(FIDO_SCALAR "${fido_scalar_default}" CACHE STRING
    "Internal scalar type of the learning library: double (hosts) or float (small FPUs)")
set_property(CACHE FIDO_SCALAR PROPERTY STRINGS double float)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

include(cmake/FidoWarnings.cmake)

# --- The core learning library: Eigen and the standard library only -------------------------------
add_library(fido
  src/assert.cpp
  src/nn/activation.cpp
  src/nn/network.cpp
  src/nn/parameters.cpp
  src/nn/trainer.cpp
  src/persist/byte_io.cpp
  src/persist/learner_io.cpp
  src/persist/load_learner.cpp
  src/persist/model_format.cpp
  $<$<BOOL:${FIDO_WITH_FILESYSTEM}>:src/persist/model_file.cpp>
  src/persist/nn_io.cpp
  src/persist/replay_io.cpp
  src/rl/delayed_credit.cpp
  src/rl/live_explorer.cpp
  src/rl/discrete/discrete_q_learner.cpp
  src/rl/discrete/discrete_q_learner_io.cpp
  src/rl/kernel/action_search.cpp
  src/rl/kernel/combined_kernel.cpp
  src/rl/kernel/credit_assignment.cpp
  src/rl/kernel/hyperparameter_search.cpp
  src/rl/kernel/incremental_cholesky.cpp
  src/rl/kernel/kernel_memory_bound.cpp
  src/rl/kernel/kernel_q_learner.cpp
  src/rl/kernel/kernel_q_learner_config.cpp
  src/rl/kernel/kernel_q_learner_io.cpp
  src/rl/kernel/transition_model.cpp
  src/rl/replay_memory.cpp
  src/rl/wire_fit/action_selection.cpp
  src/rl/wire_fit/architecture_search.cpp
  src/rl/wire_fit/control_system.cpp
  src/rl/wire_fit/control_system_config.cpp
  src/rl/wire_fit/control_system_io.cpp
  src/rl/wire_fit/memory_bound.cpp
  src/rl/wire_fit/wire_fit_q.cpp
  src/rl/wire_fit/wire_fitting.cpp
  src/util/checks.cpp
)
add_library(fido::fido ALIAS fido)
target_compile_features(fido PUBLIC cxx_std_20)
# Position-independent on hosts (so that fido links into shared libraries); not on a board, whose
# linker script has no GOT to fill in.
set_target_properties(fido PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ${fido_host_pic})
target_include_directories(fido
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fido PUBLIC Eigen3::Eigen)
if(FIDO_SCALAR STREQUAL "float")
  target_compile_definitions(fido PUBLIC FIDO_SCALAR_FLOAT)
elseif(NOT FIDO_SCALAR STREQUAL "double")
  message(FATAL_ERROR "FIDO_SCALAR must be double or float, not '${FIDO_SCALAR}'")
endif()
if(NOT FIDO_WITH_FILESYSTEM)
  # Leaves out the save/load(path) declarations (byte persistence remains) for every consumer.
  target_compile_definitions(fido PUBLIC FIDO_NO_FILESYSTEM)
  if(FIDO_BUILD_TESTS OR FIDO_BUILD_TOOLS)
    message(FATAL_ERROR "FIDO_WITH_FILESYSTEM=OFF builds the library only: "
                        "set FIDO_BUILD_TESTS=OFF and FIDO_BUILD_TOOLS=OFF")
  endif()
endif()
fido_set_warnings(fido)
# Model files name the library that wrote them (src/persist/learner_io.h, Provenance).
target_compile_definitions(fido PRIVATE "FIDO_VERSION_STRING=\"${PROJECT_VERSION}\"")

if(FIDO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  target_compile_options(fido PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(fido PUBLIC -fsanitize=address,undefined)
endif()

# --- fido::sim: the headless robot simulator and the benchmark tasks (docs/benchmark.md) ----------
add_library(fido_sim
  src/sim/arm_scene.cpp
  src/sim/body.cpp
  src/sim/drive_task.cpp
  src/sim/flash_task.cpp
  src/sim/float_task.cpp
  src/sim/kinematics.cpp
  src/sim/line_task.cpp
  src/sim/motors.cpp
  src/sim/render.cpp
  src/sim/sensors.cpp
  src/sim/simulator.cpp
  src/sim/task.cpp
  src/sim/task_support.cpp
  src/sim/thing_one.cpp
  src/sim/thing_one_tasks.cpp
  src/sim/thing_three.cpp
  src/sim/thing_three_tasks.cpp
  src/sim/thing_two.cpp
  src/sim/thing_two_tasks.cpp
  src/sim/trial_window.cpp
  src/sim/wheeled.cpp
  src/sim/world.cpp
)
add_library(fido::sim ALIAS fido_sim)
set_target_properties(fido_sim PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ${fido_host_pic}
                      EXPORT_NAME sim)
target_include_directories(fido_sim
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fido_sim PUBLIC fido::fido)
fido_set_warnings(fido_sim)

# --- Install and export, so that find_package(fido CONFIG) works ----------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS fido fido_sim EXPORT fidoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/fido DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fidoTargets NAMESPACE fido:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fido)
configure_package_config_file(cmake/fidoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fidoConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fido)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fidoConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fidoConfig.cmake ${PROJECT_BINARY_DIR}/fidoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fido)

# --- The benchmark runner and the `fido` program (docs/benchmark.md) ------------------------------
if(FIDO_BUILD_TOOLS)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 CONFIG REQUIRED)
  add_library(fido_bench
    src/bench/bench.cpp
    src/bench/latency_stats.cpp
    src/bench/learners.cpp
    src/bench/live.cpp
    src/bench/report.cpp
    src/bench/retraining.cpp
    src/bench/run.cpp
    src/bench/statistics.cpp
  )
  add_library(fido::bench ALIAS fido_bench)
  set_target_properties(fido_bench PROPERTIES CXX_EXTENSIONS OFF)
  # fido_bench needs only the Task interface (include/fido/sim/task.h); the tasks come in through a
  # factory, so only the program (src/cli) links fido::sim.
  find_package(Threads REQUIRED)
  target_link_libraries(fido_bench PUBLIC fido::fido PRIVATE nlohmann_json::nlohmann_json
                        Threads::Threads)
  fido_set_warnings(fido_bench)

  if(FIDO_BUILD_SERVE)
    # fido::serve: the training app's session, HTTP server and embedded page (docs/protocol.md).
    find_package(PkgConfig REQUIRED)
    pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
    file(GLOB fido_web_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/*)
    list(SORT fido_web_files)
    string(REPLACE ";" "|" fido_web_list "${fido_web_files}")
    set(fido_web_cpp ${PROJECT_BINARY_DIR}/generated/web_assets.cpp)
    add_custom_command(OUTPUT ${fido_web_cpp}
      COMMAND ${CMAKE_COMMAND} -DOUTPUT=${fido_web_cpp} "-DFILES=${fido_web_list}"
              -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
      DEPENDS ${fido_web_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
      COMMENT "Embedding web/ into the fido program"
      VERBATIM)
    # The HTTP server is Boost.Beast on Boost.Asio (header-only, Debian's libboost-dev).
    find_package(Boost 1.74 REQUIRED)
    add_library(fido_serve
      src/serve/api_request.cpp
      src/serve/command_queue.cpp
      src/serve/http_server.cpp
      src/serve/learner_kind.cpp
      src/serve/model_saver.cpp
      src/serve/protocol_robot.cpp
      src/serve/robot_link.cpp
      src/serve/robot_protocol.cpp
      src/serve/sim_robot.cpp
      src/serve/status_json.cpp
      src/serve/status_publisher.cpp
      src/serve/training_session.cpp
      ${fido_web_cpp}
    )
    add_library(fido::serve ALIAS fido_serve)
    set_target_properties(fido_serve PROPERTIES CXX_EXTENSIONS OFF)
    target_include_directories(fido_serve PRIVATE ${PROJECT_SOURCE_DIR}/src/serve)
    target_link_libraries(fido_serve PUBLIC fido::fido fido::sim
                          PRIVATE nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
    fido_set_warnings(fido_serve)
  endif()

  add_subdirectory(src/cli)
endif()

if(FIDO_BOARD)
  add_subdirectory(boards/${FIDO_BOARD})
endif()
if(FIDO_BUILD_PYTHON)
  # A sanitized extension cannot load into an interpreter that was not started with the sanitizer
  # runtime; a board has no Python.
  if(FIDO_SANITIZE OR FIDO_BOARD OR NOT FIDO_WITH_FILESYSTEM)
    message(FATAL_ERROR "FIDO_BUILD_PYTHON needs a host build with FIDO_WITH_FILESYSTEM, without FIDO_SANITIZE")
  endif()
  add_subdirectory(src/python)
endif()
if(FIDO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(FIDO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FIDO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
