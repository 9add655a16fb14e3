# Firmware: Fido learns the paper's Flash task on the board, and reports what it cost.
add_executable(mcu_flash main.cpp)
target_link_libraries(mcu_flash PRIVATE fido::fido fido::sim fido_board)
fido_set_warnings(mcu_flash)
set_target_properties(mcu_flash PROPERTIES SUFFIX .elf)
add_custom_command(TARGET mcu_flash POST_BUILD
  COMMAND ${CMAKE_SIZE} $<TARGET_FILE:mcu_flash>
  COMMENT "Code and data sizes of the firmware")
