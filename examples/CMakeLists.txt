if(FIDO_BOARD)
  # Firmware for the board (boards/${FIDO_BOARD}); the host example needs a host.
  add_subdirectory(mcu_flash)
  return()
endif()

# The README's first program. It links only the public target, as a user's robot program would.
add_executable(fido_hello hello_fido.cpp)
target_link_libraries(fido_hello PRIVATE fido::fido)
fido_set_warnings(fido_hello)
