cmake_minimum_required(VERSION 3.25)
project(orientd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ORIENTD_WERROR "Treat warnings as errors" OFF)
# Debian's ccache, when installed, so that builds of the same sources with the same flags are
# compiled once: the .deb build (scripts/build-deb) then reuses the `ci` preset's objects. A build
# without it (or with -DORIENTD_CCACHE=OFF) is the same build, only slower.
option(ORIENTD_CCACHE "Compile through ccache when it is installed" ON)
if(ORIENTD_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(ORIENTD_CCACHE_PROGRAM ccache)
  if(ORIENTD_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${ORIENTD_CCACHE_PROGRAM})
  endif()
endif()
set(ORIENTD_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address,undefined' or 'thread'")
include(CTest)
include(GNUInstallDirs)  # bin, share/doc/orientd, and /etc when the prefix is /usr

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
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
# -Wno-restrict is a GCC option: clang (the fuzz build) does not know it and warned once per file.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(orientd_warnings INTERFACE -Wno-restrict)
endif()
if(ORIENTD_WERROR)
  target_compile_options(orientd_warnings INTERFACE -Werror)
endif()
if(ORIENTD_SANITIZE)
  add_compile_options(-fsanitize=${ORIENTD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_compile_definitions(ORIENTD_CONTRACTS)  # pipeline/contract.hpp: contract checks on
  add_link_options(-fsanitize=${ORIENTD_SANITIZE})
endif()
# Deterministic floating point: never -ffast-math; keep FMA contraction off so replay output
# is byte-identical across builds of the same code.
add_compile_options(-ffp-contract=off)

# Debug information for the shipped libraries and programs (the packaged presets: it goes to the
# dbgsym package). Not for the tests and benchmarks, which are not shipped: with -g a test object
# was 21 times larger and compiled a fifth slower (output_cycle_test, measured), in two trees per CI run.
option(ORIENTD_DEBUG_INFO "Compile the libraries and programs with -g (not the tests and benchmarks)" OFF)
if(ORIENTD_DEBUG_INFO)
  add_compile_options(-g)
endif()

# Unity build of the libraries and programs: each target's sources compiled as a few combined
# files, so that Eigen, the standard library and toml++ are parsed once per batch rather than
# once per file (header parsing is most of a file's compile). The tests stay one file per test.
option(ORIENTD_UNITY "Compile the libraries and programs as unity files" ON)
set(CMAKE_UNITY_BUILD ${ORIENTD_UNITY})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
add_subdirectory(pipeline)
add_subdirectory(config)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(daemon)
set(CMAKE_UNITY_BUILD OFF)

if(ORIENTD_DEBUG_INFO)
  # Directories added from here on (tests/, bench/, the fuzz targets) start without it.
  get_directory_property(orientd_dir_options COMPILE_OPTIONS)
  list(REMOVE_ITEM orientd_dir_options -g)
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${orientd_dir_options}")
endif()

# The service: unit, system user, docs (paths relative to CMAKE_INSTALL_PREFIX, /usr for the .deb).
# systemd's unit and sysusers directories are lib/… under the prefix on every architecture, not
# CMAKE_INSTALL_LIBDIR (lib/x86_64-linux-gnu on Debian), which GNUInstallDirs has no name for.
install(FILES systemd/orientd.service DESTINATION lib/systemd/system)
install(FILES systemd/orientd.sysusers DESTINATION lib/sysusers.d RENAME orientd.conf)
install(FILES README.md docs/runtime.md docs/config.md docs/can-interface.md docs/orientd.dbc docs/tracker-protocol.md docs/adc-ads8688.md docs/systemd.md docs/board-bringup.md board/cm4/orientd-cm4.dts
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The .deb: changelog, copyright, manual pages and CPack's control fields (scripts/build-deb).
include(packaging/package.cmake)

option(ORIENTD_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz)" OFF)
if(ORIENTD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The sanitizer presets turn the benchmarks off: they run nothing there and cost build time in CI.
option(ORIENTD_BENCH "Build the benchmarks and reproduction programs (bench/)" ON)
if(BUILD_TESTING)
  add_subdirectory(tests)
  if(ORIENTD_BENCH)
    add_subdirectory(bench)
  endif()
endif()
