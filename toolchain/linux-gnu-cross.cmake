# Shared part of the Debian cross toolchain files (aarch64-linux-gnu.cmake, arm-linux-gnueabihf.cmake).
# The including file sets USV_CROSS_TRIPLE, USV_CROSS_PROCESSOR and USV_CROSS_QEMU first.
#
# Compilers: Debian's g++-<triple> (apt-get install g++-aarch64-linux-gnu / g++-arm-linux-gnueabihf).
# Target libraries and headers: Debian's cross sysroot /usr/<triple> (libc6-dev-<arch>-cross,
# libstdc++-12-dev-<arch>-cross, pulled in by the compiler package).
# Eigen: header-only, the host's /usr/include/eigen3 (libeigen3-dev) is reused.
# GoogleTest: built from Debian's sources /usr/src/googletest (package googletest) with the
# cross compiler, see tests/CMakeLists.txt. libsodium: Debian multiarch's static archive
# /usr/lib/<triple>/libsodium.a (libsodium-dev:<arch>), see cmake/Sodium.cmake.
# Google Benchmark: not built when cross-compiling.
# Tests: run under qemu user emulation (Debian qemu-user) through CMAKE_CROSSCOMPILING_EMULATOR.

set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${USV_CROSS_PROCESSOR})

set(CMAKE_C_COMPILER ${USV_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${USV_CROSS_TRIPLE}-g++)
set(CMAKE_STRIP ${USV_CROSS_TRIPLE}-strip CACHE FILEPATH "strip for the target")

set(USV_CROSS_SYSROOT /usr/${USV_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH ${USV_CROSS_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Eigen is header-only and architecture independent: take the host's package configuration
# (an explicit <Pkg>_DIR is honoured regardless of the find-root-path mode).
if(NOT DEFINED Eigen3_DIR AND EXISTS /usr/share/eigen3/cmake/Eigen3Config.cmake)
  set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3 package configuration (host, header-only)")
endif()

# Same numbers on every target: GCC contracts a*b+c into one fused multiply-add by default on
# targets that have one (aarch64, and armhf with VFPv4), x86-64 without -march has none, so the
# native and the cross builds would round differently. See docs/cross.md.
set(CMAKE_C_FLAGS_INIT "-ffp-contract=off ${USV_CROSS_EXTRA_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off ${USV_CROSS_EXTRA_FLAGS}")

# Cross-built executables (tests, gtest_discover_tests at build time) run under qemu, with the
# cross sysroot's C library forced (docs/cross.md, "One C library per target"). qemu's -L
# falls back to the host's path when a prefixed one is missing, so the cross loader, which
# searches /lib/<triple> before its own directory, picks up Debian multiarch's libc6:<arch> once
# a multiarch package (libsodium-dev:<arch>) is installed: two C libraries in one process,
# threaded programs hang (aarch64) or crash (armhf). LD_LIBRARY_PATH is searched first.
find_program(USV_QEMU_PROGRAM ${USV_CROSS_QEMU})
if(USV_QEMU_PROGRAM)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${USV_QEMU_PROGRAM};-L;${USV_CROSS_SYSROOT};-E;LD_LIBRARY_PATH=${USV_CROSS_SYSROOT}/lib)
endif()
