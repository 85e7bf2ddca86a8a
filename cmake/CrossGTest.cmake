# GoogleTest for a cross build: compiled from Debian's sources (package googletest,
# /usr/src/googletest) with the cross compiler, no download. Provides GTest::gtest and
# GTest::gtest_main like find_package(GTest) does natively.
set(USV_GTEST_SOURCE_DIR /usr/src/googletest CACHE PATH "GoogleTest sources built for the target when cross-compiling")
if(NOT EXISTS ${USV_GTEST_SOURCE_DIR}/CMakeLists.txt)
  message(FATAL_ERROR "Cross-compiling the tests needs GoogleTest's sources in ${USV_GTEST_SOURCE_DIR} "
                      "(apt-get install googletest), or -DUSV_BUILD_TESTS=OFF")
endif()
set(BUILD_GMOCK OFF)
set(INSTALL_GTEST OFF)
add_subdirectory(${USV_GTEST_SOURCE_DIR} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL SYSTEM)
