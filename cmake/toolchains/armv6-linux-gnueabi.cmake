# ARMv6 Linux (Raspberry Pi Zero / Pi 1 class, ARM1176JZF-S), for Debian's g++-arm-linux-gnueabi
# (armel). Debian's armhf libraries are built for ARMv7, so programs link statically against the
# armel ones, compiled here for ARMv6 with the VFP in softfp mode. Runs under
# `qemu-arm -cpu arm1176` (Debian qemu-user); ctest and gtest discovery use it through
# CMAKE_CROSSCOMPILING_EMULATOR.
#   cmake -S . -B build-armv6 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/armv6-linux-gnueabi.cmake \
#         -DGTest_DIR=<googletest built for armel>/lib/cmake/GTest
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv6)

set(CMAKE_C_COMPILER arm-linux-gnueabi-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabi-g++)

set(FIDO_ARMV6_FLAGS "-march=armv6 -mfpu=vfp -mfloat-abi=softfp -marm")
set(CMAKE_C_FLAGS_INIT "${FIDO_ARMV6_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${FIDO_ARMV6_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")

set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm -cpu arm1176 CACHE STRING "Runs target programs")

# Target libraries come from the armel root; header-only packages (Eigen, CLI11, nlohmann-json)
# from the host.
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
