cmake_minimum_required(VERSION 3.25)
project(flatcut VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the service and the benchmarks are only meaningful optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(FLATCUT_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLATCUT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(FLATCUT_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FLATCUT_TESTS "Build the GoogleTest suites" ON)
option(FLATCUT_SERVICE "Build the HTTP service flatcutd (needs Boost.Beast, Protobuf, OpenSSL, zlib; its tests cpprestsdk)" ON)

add_library(flatcut_warnings INTERFACE)
target_compile_options(flatcut_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wdouble-promotion)

if(FLATCUT_SANITIZE OR FLATCUT_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FLATCUT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FLATCUT_FUZZ needs clang (use the 'fuzz' preset)")
  endif()
  # Coverage instrumentation for the library code the fuzzers reach.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(OpenMesh REQUIRED)

add_subdirectory(core)
add_subdirectory(document)
add_subdirectory(cli)
if(FLATCUT_SERVICE)
  add_subdirectory(server)
endif()

if(FLATCUT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLATCUT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
