if(FIDO_BOARD)
  # Firmware for the board (boards/${FIDO_BOARD}); the host example needs a host.
  add_subdirectory(mcu_flash)
  return()
endif()

# The README's first program. It links only the public target, as a user's robot program would.
add_executable(fido_hello hello_fido.cpp)
target_link_libraries(fido_hello PRIVATE fido::fido)
fido_set_warnings(fido_hello)

# The microcontroller firmware's code on a host board stub (boards/host), for callgrind's
# instruction counts next to the Cortex-M4F ones (scripts/ci-arm.sh, docs/small-hardware.md).
add_executable(mcu_flash_host mcu_flash/main.cpp ${PROJECT_SOURCE_DIR}/boards/host/board.cpp)
target_include_directories(mcu_flash_host PRIVATE ${PROJECT_SOURCE_DIR}/boards)
target_link_libraries(mcu_flash_host PRIVATE fido::fido fido::sim)
fido_set_warnings(mcu_flash_host)
