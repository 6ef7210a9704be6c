cmake_minimum_required(VERSION 3.25)
project(handeye VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# ccache, when the developer has it, makes the several build trees (Release, ASan) cheap to keep.
find_program(HANDEYE_CCACHE ccache)
if(HANDEYE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${HANDEYE_CCACHE})
endif()

option(HANDEYE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HANDEYE_BUILD_TESTS "Build the Catch2 test suites" ON)
option(HANDEYE_BUILD_BENCH "Build the Google Benchmark binaries" ON)

# One place for warnings, applied to our own targets only (third-party headers are SYSTEM).
add_library(handeye_warnings INTERFACE)
target_compile_options(handeye_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror=return-type)
# GCC 12 at -O3 reports -Wrestrict inside libstdc++'s char_traits for ordinary std::string
# concatenation (GCC bug 105651, fixed in GCC 13); it points at no line of ours, so it is off for
# GCC 12 only.
target_compile_options(handeye_warnings INTERFACE
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)

if(HANDEYE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # Under __SANITIZE_ADDRESS__ Eigen switches to its own aligned malloc, while Debian's PCL was built
  # with plain malloc: PCL objects built in our code and freed in libpcl (or back) then free a
  # pointer the other side did not allocate (ASan: heap-buffer-overflow in handmade_aligned_free).
  # glibc and ASan both return 16-byte aligned blocks on x86-64, as Eigen's default build assumes.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HandeyeDependencies)

add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(api)
add_subdirectory(server)

if(HANDEYE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HANDEYE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
