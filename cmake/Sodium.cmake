# libsodium (Debian libsodium-dev) as the imported target usv::sodium: the only cryptography of
# the project (hal/link, docs/link.md).
#
# Native builds: the host's shared libsodium (/usr/include/sodium.h, libsodium.so).
#
# Cross builds (toolchain/, docs/cross.md "libsodium"): one C library per target, the cross
# sysroot's /usr/<triple>. libsodium comes from Debian multiarch (libsodium-dev:arm64 /
# libsodium-dev:armhf), whose shared library would bring the multiarch libc6:<arch> beside the
# cross toolchain's libc at run time; so the multiarch *static* archive
# /usr/lib/<triple>/libsodium.a is linked into the program, and nothing of /usr/lib/<triple> is
# loaded when it runs. The headers (the same files for every architecture, Multi-Arch: same) are
# reached through a build-tree folder holding only links to sodium.h and sodium/, never by adding
# the host's /usr/include to a cross compile.
find_package(Threads REQUIRED)

if(CMAKE_CROSSCOMPILING)
  if(NOT DEFINED USV_CROSS_TRIPLE)
    message(FATAL_ERROR "cmake/Sodium.cmake: cross builds use toolchain/<triple>.cmake (USV_CROSS_TRIPLE)")
  endif()
  set(arch_hint "arm64")
  if(USV_CROSS_TRIPLE MATCHES "^arm-")
    set(arch_hint "armhf")
  endif()
  set(install_hint "dpkg --add-architecture ${arch_hint} && apt-get update && apt-get install libsodium-dev:${arch_hint}")
  find_library(USV_SODIUM_LIBRARY NAMES libsodium.a PATHS /usr/lib/${USV_CROSS_TRIPLE}
               NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
  if(NOT USV_SODIUM_LIBRARY OR NOT EXISTS /usr/include/sodium.h OR NOT IS_DIRECTORY /usr/include/sodium)
    message(FATAL_ERROR "libsodium for ${USV_CROSS_TRIPLE} not found (/usr/lib/${USV_CROSS_TRIPLE}/libsodium.a, "
                        "/usr/include/sodium.h): ${install_hint} (./run.sh does it)")
  endif()
  set(USV_SODIUM_INCLUDE_DIR ${CMAKE_BINARY_DIR}/sodium-include)
  file(MAKE_DIRECTORY ${USV_SODIUM_INCLUDE_DIR})
  file(CREATE_LINK /usr/include/sodium.h ${USV_SODIUM_INCLUDE_DIR}/sodium.h SYMBOLIC)
  file(CREATE_LINK /usr/include/sodium ${USV_SODIUM_INCLUDE_DIR}/sodium SYMBOLIC)
  add_library(usv::sodium STATIC IMPORTED)
else()
  find_path(USV_SODIUM_INCLUDE_DIR sodium.h)
  find_library(USV_SODIUM_LIBRARY NAMES sodium)
  if(NOT USV_SODIUM_INCLUDE_DIR OR NOT USV_SODIUM_LIBRARY)
    message(FATAL_ERROR "libsodium not found: apt-get install libsodium-dev (./run.sh does it)")
  endif()
  add_library(usv::sodium UNKNOWN IMPORTED)
endif()
set_target_properties(usv::sodium PROPERTIES IMPORTED_LOCATION ${USV_SODIUM_LIBRARY}
                                             INTERFACE_INCLUDE_DIRECTORIES ${USV_SODIUM_INCLUDE_DIR}
                                             INTERFACE_LINK_LIBRARIES Threads::Threads)
