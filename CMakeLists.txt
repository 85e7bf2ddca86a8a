cmake_minimum_required(VERSION 3.25)
project(usv_formation VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every executable of a preset lands in build/<preset>/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(USV_WERROR "Treat compiler warnings as errors" ON)
option(USV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(USV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(cmake/Warnings.cmake)
include(cmake/Sodium.cmake)

option(USV_SANITIZE_THREAD "Build with ThreadSanitizer (the tsan preset)" OFF)
if(USV_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(USV_SANITIZE)
  # vptr: the vessel-side libraries are built without RTTI, which UBSan's vptr check needs.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(control)
add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(sim_host)

if(USV_BUILD_TESTS)
  if(CMAKE_CROSSCOMPILING)
    include(cmake/CrossGTest.cmake)
  else()
    find_package(GTest REQUIRED)
  endif()
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
