cmake_minimum_required(VERSION 3.25)
project(LapSurgieConsole VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Surgeon console for humanoid laparoscopy with wristed instruments")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# LAPSURGIE_CORE_ONLY builds core and its tests alone: no Qt, Fast DDS or
# GStreamer is looked for, which proves core's independence of them.
option(LAPSURGIE_CORE_ONLY "Build only core and tests/core (no Qt, DDS, GStreamer)" OFF)
option(LAPSURGIE_WERROR "Treat warnings in project code as errors" OFF)
option(LAPSURGIE_BUILD_TESTS "Build the tests" ON)
option(LAPSURGIE_BUILD_BENCH "Build the benchmarks" ON)
option(LAPSURGIE_FUZZ "Build the libFuzzer targets of tests/fuzz (the fuzz preset, clang)" OFF)

# Project code is built with strict warnings; imported (third-party) targets
# are SYSTEM includes by default, so their headers stay quiet.
function(lapsurgie_strict_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(LAPSURGIE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # GCC 12 at -O3 (Release) reports -Wrestrict inside libstdc++'s own
  # `"literal" + std::string&&`: a known false positive (GCC bug 105329).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-Wno-restrict>)
  endif()
endfunction()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
# Objects name source files relative to the tree, so a clone in another
# directory compiles to the same bytes and hits ccache (docs/ci.md).
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=)

if(LAPSURGIE_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(resources)
add_subdirectory(core)
if(NOT LAPSURGIE_CORE_ONLY)
  add_subdirectory(devices)
  add_subdirectory(ui)
  add_subdirectory(app)
  add_subdirectory(packaging)
endif()
if(LAPSURGIE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LAPSURGIE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(LAPSURGIE_BUILD_BENCH AND NOT LAPSURGIE_CORE_ONLY)
  add_subdirectory(bench)
endif()
