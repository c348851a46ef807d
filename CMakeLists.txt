cmake_minimum_required(VERSION 3.25)
project(tessera VERSION 0.1.0 LANGUAGES CXX)

# Conventions every target shares. Determinism rule: no FMA contraction and no
# fast-math anywhere, so the same inputs give the same bits at every lane width.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TESSERA_WERROR "Treat warnings as errors" OFF)
option(TESSERA_BUILD_TESTS "Build the test suite" ON)
option(TESSERA_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
set(TESSERA_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address,undefined' or 'thread'")

# The instruction set the build targets (docs/adr/0008-simd-build-target-and-lanes.md).
# "auto" (the default) is the highest level the configuring machine's CPU runs:
# x86-64-v4 (AVX-512, where a Float<16> is one register), else x86-64-v3 (AVX2,
# FMA, BMI2; every x86-64 CPU since 2013-2015), else x86-64, the portable
# fallback. Name a level to build for other machines than this one. With
# -ffp-contract=off no FMA is formed from separate operations, so every level
# computes the same bits.
set(TESSERA_ARCH "auto" CACHE STRING "Target instruction set (-march): auto, x86-64-v4, x86-64-v3, x86-64, native")
set(tessera_march "${TESSERA_ARCH}")
if(TESSERA_ARCH STREQUAL "auto")
  try_run(arch_probe_ran arch_probe_compiled ${CMAKE_BINARY_DIR}/arch_probe ${CMAKE_SOURCE_DIR}/cmake/arch_probe.cpp
          RUN_OUTPUT_VARIABLE tessera_probe)
  if(NOT arch_probe_compiled OR NOT arch_probe_ran EQUAL 0 OR NOT tessera_probe MATCHES "^x86-64(-v[34])?;(no)?prfchw$")
    message(FATAL_ERROR "TESSERA_ARCH=auto: the CPU probe cmake/arch_probe.cpp failed (output '${tessera_probe}'); "
                        "name a level instead, e.g. -DTESSERA_ARCH=x86-64-v3")
  endif()
  list(GET tessera_probe 0 tessera_march)
  list(GET tessera_probe 1 tessera_probe_prfchw)
  # PREFETCHW is in no level; a build for this machine uses it where the CPU has it (a hint: the
  # images do not change).
  if(tessera_probe_prfchw STREQUAL "prfchw")
    set(tessera_extra_isa -mprfchw)
  endif()
endif()
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-march=${tessera_march}" tessera_march_accepted_${tessera_march})
if(NOT tessera_march_accepted_${tessera_march})
  message(FATAL_ERROR "TESSERA_ARCH=${TESSERA_ARCH}: the compiler does not accept -march=${tessera_march}; "
                      "expected auto, x86-64-v4, x86-64-v3, x86-64 or another -march value")
endif()
message(STATUS "tessera: TESSERA_ARCH=${TESSERA_ARCH}: building with -march=${tessera_march} ${tessera_extra_isa}")
# -mneeded marks the objects with the ISA level they need (GNU_PROPERTY_X86_ISA_1_NEEDED), so that
# on a CPU without it glibc's loader stops the program with "CPU ISA level is lower than required"
# before any instruction of the level runs (static initialisers included).
add_compile_options(-march=${tessera_march} ${tessera_extra_isa} -mneeded -ffp-contract=off -fno-fast-math -Wall -Wextra -Wpedantic -Wno-psabi)
if(TESSERA_WERROR)
  add_compile_options(-Werror)
endif()
if(TESSERA_SANITIZE)
  add_compile_options(-fsanitize=${TESSERA_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TESSERA_SANITIZE})
endif()

find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)  # libjpeg-turbo (docs/adr/0005-jpeg-libjpeg-turbo.md)
find_package(Threads REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# Scene loaders (docs/adr/0007-scene-loaders.md): tinygltf and tinyobjloader are compiled from their
# headers into the library (src/scene/tiny_*_impl.cpp), so only their include paths are needed;
# tinygltf's JSON parser is nlohmann-json.
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_path(TINYOBJLOADER_INCLUDE_DIR tiny_obj_loader.h REQUIRED)

# The library: every .cpp under src/ except tests, benchmarks and the tools.
file(GLOB_RECURSE TESSERA_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER TESSERA_SOURCES EXCLUDE REGEX "_test\\.cpp$|_bench\\.cpp$|/src/tools/")
add_library(tessera STATIC ${TESSERA_SOURCES})
target_include_directories(tessera PUBLIC include PRIVATE src)
target_link_libraries(tessera PUBLIC PNG::PNG JPEG::JPEG Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(tessera SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR} ${TINYOBJLOADER_INCLUDE_DIR})

# The command-line tool.
file(GLOB TESSERA_TOOL_SOURCES CONFIGURE_DEPENDS src/tools/tessera/*.cpp)
list(FILTER TESSERA_TOOL_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_executable(tessera_cli ${TESSERA_TOOL_SOURCES})
set_target_properties(tessera_cli PROPERTIES OUTPUT_NAME tessera)
target_include_directories(tessera_cli PRIVATE src)
target_link_libraries(tessera_cli PRIVATE tessera CLI11::CLI11)

if(TESSERA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE TESSERA_TEST_SOURCES CONFIGURE_DEPENDS src/*_test.cpp tests/*_test.cpp)
  add_executable(tessera_tests ${TESSERA_TEST_SOURCES})
  target_include_directories(tessera_tests PRIVATE src tests)
  target_link_libraries(tessera_tests PRIVATE tessera GTest::gtest GTest::gtest_main)
  target_compile_definitions(tessera_tests PRIVATE
    TESSERA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TESSERA_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data"
    TESSERA_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    TESSERA_CLI_PATH="$<TARGET_FILE:tessera_cli>")
  add_dependencies(tessera_tests tessera_cli)
  include(GoogleTest)
  gtest_discover_tests(tessera_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

if(TESSERA_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  file(GLOB_RECURSE TESSERA_BENCH_SOURCES CONFIGURE_DEPENDS src/*_bench.cpp)
  if(benchmark_FOUND AND TESSERA_BENCH_SOURCES)
    add_executable(tessera_microbench ${TESSERA_BENCH_SOURCES})
    target_include_directories(tessera_microbench PRIVATE src)
    target_link_libraries(tessera_microbench PRIVATE tessera benchmark::benchmark benchmark::benchmark_main)
  endif()
endif()
