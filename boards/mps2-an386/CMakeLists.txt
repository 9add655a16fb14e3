# Board support for the Arm MPS2+ AN386 (Cortex-M4F) under QEMU. Targets link fido_board to get
# the startup code, the linker script, semihosting stdio and the heap accounting.
add_library(fido_board STATIC startup.cpp board.cpp)
target_include_directories(fido_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(fido_board PUBLIC cxx_std_20)
set(fido_board_ld ${CMAKE_CURRENT_SOURCE_DIR}/mps2-an386.ld)

# The C library is newlib-nano: its malloc asks _sbrk for what it needs (full newlib's grows the
# heap in 4 KiB pages, which wastes up to a page of a small heap and hides the high-water mark).
# The C++ library is the full libstdc++: the toolchain's libstdc++_nano is built without
# exceptions, so every throw from the library (std::invalid_argument on a bad call) would end in
# std::terminate. nano.specs renames -lstdc++ to -lstdc++_nano, so the full archives are named by
# path, ahead of the driver's own libraries.
separate_arguments(fido_board_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS}")
foreach(lib stdc++ supc++)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} ${fido_board_flags} -print-file-name=lib${lib}.a
                  OUTPUT_VARIABLE fido_board_lib${lib} OUTPUT_STRIP_TRAILING_WHITESPACE)
endforeach()

# rdimon: semihosting system calls (stdio through QEMU). -nostartfiles: startup.cpp replaces
# crt0 (see there why).
target_link_options(fido_board PUBLIC
  -T${fido_board_ld} --specs=nano.specs --specs=rdimon.specs -nostartfiles
  -Wl,--wrap=_sbrk -Wl,-Map=$<TARGET_PROPERTY:NAME>.map)
target_link_libraries(fido_board PUBLIC ${fido_board_libstdc++} ${fido_board_libsupc++})
set_target_properties(fido_board PROPERTIES INTERFACE_LINK_DEPENDS ${fido_board_ld})
