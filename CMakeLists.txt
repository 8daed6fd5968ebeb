cmake_minimum_required(VERSION 3.25)
project(orientd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ORIENTD_WERROR "Treat warnings as errors" OFF)
set(ORIENTD_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address,undefined' or 'thread'")
include(CTest)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(CLI11 REQUIRED)

# Warnings for all project targets (one place, inherited through this interface target).
# -Wnull-dereference is left out: GCC 12 reports it from libstdc++ code inlined into CLI11 under
# TSan (a false positive that -Werror would turn into a failed build).
add_library(orientd_warnings INTERFACE)
target_compile_options(orientd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wno-restrict -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(ORIENTD_WERROR)
  target_compile_options(orientd_warnings INTERFACE -Werror)
endif()
if(ORIENTD_SANITIZE)
  add_compile_options(-fsanitize=${ORIENTD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ORIENTD_SANITIZE})
endif()
# Deterministic floating point: never -ffast-math; keep FMA contraction off so replay output
# is byte-identical across builds of the same code.
add_compile_options(-ffp-contract=off)

add_subdirectory(pipeline)
add_subdirectory(config)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(daemon)

if(BUILD_TESTING)
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()
