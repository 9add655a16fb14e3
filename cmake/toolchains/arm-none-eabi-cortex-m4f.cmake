# Bare-metal Cortex-M4F (single-precision FPU), e.g. the MPS2-AN386 board under
# `qemu-system-arm -M mps2-an386`. Debian packages: gcc-arm-none-eabi,
# libstdc++-arm-none-eabi-newlib. Use with
#   cmake -S . -B build-mcu -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-none-eabi-cortex-m4f.cmake \
#         -DFIDO_BOARD=mps2-an386
# (the board's CMake turns the float scalar on and the file system off; see boards/).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_RANLIB arm-none-eabi-ranlib)
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size tool")
# The compiler cannot link a program without the board's startup code: test it as a library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(FIDO_MCU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
# Eigen: no SIMD here, so no over-aligned allocations (saves heap on every vector).
set(CMAKE_CXX_FLAGS_INIT
    "${FIDO_MCU_FLAGS} -ffunction-sections -fdata-sections -DEIGEN_DONT_VECTORIZE -DEIGEN_MAX_ALIGN_BYTES=0 -DEIGEN_NO_IO")
set(CMAKE_C_FLAGS_INIT "${FIDO_MCU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${FIDO_MCU_FLAGS} -Wl,--gc-sections")

# Only header-only host packages (Eigen) are found outside the target's root.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
