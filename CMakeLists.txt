cmake_minimum_required(VERSION 3.25)
project(longjump VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(LONGJUMP_WERROR "Treat warnings as errors" OFF)
option(LONGJUMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LONGJUMP_BUILD_TESTS "Build the tests" ON)
option(LONGJUMP_BUILD_BENCH "Build the benchmarks" ON)
# The libFuzzer targets of tests/fuzz, with clang++ (the `fuzz` preset). Every library is then
# instrumented for coverage and built with AddressSanitizer and UndefinedBehaviorSanitizer.
option(LONGJUMP_FUZZ "Build the libFuzzer targets (clang++ only)" OFF)

# Determinism (docs/design.md §7): no fast-math, no FMA contraction that depends on the target.
add_compile_options(-fno-fast-math -ffp-contract=off)
include(cmake/portable_flags.cmake)
longjump_refuse_nonportable_flags()

set(LONGJUMP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports std::string concatenation at -O3 as overlapping memcpy (GCC bug 105329).
  # (Clang has no -Wrestrict, and refuses to be told to silence a warning it does not know.)
  list(APPEND LONGJUMP_WARNINGS -Wno-restrict)
endif()
if(LONGJUMP_WERROR)
  list(APPEND LONGJUMP_WARNINGS -Werror)
endif()

if(LONGJUMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(LONGJUMP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LONGJUMP_FUZZ needs clang++ (libFuzzer): use the `fuzz` preset")
  endif()
  # fuzzer-no-link: coverage instrumentation everywhere; only the fuzz targets link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Protobuf REQUIRED)
find_package(cppzmq REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
find_package(Threads REQUIRED)

# Our own code gets the strict warnings; generated protobuf code does not.
function(longjump_target_warnings target)
  target_compile_options(${target} PRIVATE ${LONGJUMP_WARNINGS})
endfunction()

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(worker)
add_subdirectory(master)

if(LONGJUMP_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
elseif(LONGJUMP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(LONGJUMP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
