# The `fido` program. fido_cli_lib holds everything but main(), so that tests can run the
# command line in-process with fake tasks.
add_library(fido_cli_lib STATIC cli.cpp live_options.cpp progress_bar.cpp)
target_include_directories(fido_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fido_cli_lib PUBLIC fido::bench PRIVATE CLI11::CLI11)
fido_set_warnings(fido_cli_lib)

# main() needs the real tasks (fido::sim::make_task).
if(TARGET fido::sim)
  add_executable(fido_cli main.cpp)
  set_target_properties(fido_cli PROPERTIES OUTPUT_NAME fido)
  target_link_libraries(fido_cli PRIVATE fido_cli_lib fido::sim)
  fido_set_warnings(fido_cli)
  # serve_command.cpp runs the real server on the simulator; without fido::serve (cross builds)
  # the program answers `fido serve` with "this build of fido has no serve command".
  if(TARGET fido_serve)
    pkg_check_modules(QRENCODE REQUIRED IMPORTED_TARGET libqrencode)
    add_library(fido_serve_command STATIC serve_command.cpp terminal_qr.cpp)
    target_link_libraries(fido_serve_command PUBLIC fido_cli_lib PRIVATE fido::serve
                          PkgConfig::QRENCODE)
    fido_set_warnings(fido_serve_command)
    target_link_libraries(fido_cli PRIVATE fido_serve_command)
    target_compile_definitions(fido_cli PRIVATE FIDO_HAVE_SERVE)
  endif()
endif()
