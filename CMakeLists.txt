cmake_minimum_required(VERSION 3.25)
project(trussplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(TRUSSPLAN_BUILD_TESTS "Build the test suite" ON)
option(TRUSSPLAN_BUILD_BENCHMARKS "Build the benchmarks" ON)
# The page of `trussplan serve` (web/): three.js and the bundler come from npm at build time.
option(TRUSSPLAN_WEB "Build the web viewer page of trussplan serve (needs node and npm)" ON)
# Off by default: the binary runs on any x86-64 machine, and the rule kernel picks the processor's
# vector instructions at run time (search/include/trussplan/search/rule_kernel.hpp).
option(TRUSSPLAN_NATIVE "Compile everything for this machine's processor only (-march=native)" OFF)
# Sanitizers for every target, e.g. "address,undefined" (scripts/sanitize.sh). Undefined behaviour
# then stops the program (no recovery), so a test that meets it fails.
set(TRUSSPLAN_SANITIZE "" CACHE STRING "Sanitizers for every target (-fsanitize=...), e.g. address,undefined")
# libFuzzer targets from tests/fuzz/fuzz_*.cpp (scripts/fuzz.sh); needs clang. Every target is then
# built with coverage instrumentation (-fsanitize=fuzzer-no-link).
option(TRUSSPLAN_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
# `import trussplan` (python/, docs/python.md): built when Python 3 and pybind11 are found.
option(TRUSSPLAN_PYTHON "Build the Python module when Python 3 and pybind11 are found" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false -Wrestrict positives inside libstdc++ string code at -O2.
  add_compile_options(-Wno-restrict)
  # The rule kernel passes GCC vector types between inline functions; the ABI note is moot.
  add_compile_options(-Wno-psabi)
endif()
if(TRUSSPLAN_NATIVE)
  add_compile_options(-march=native)
endif()
if(TRUSSPLAN_SANITIZE)
  add_compile_options(-fsanitize=${TRUSSPLAN_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TRUSSPLAN_SANITIZE})
endif()
if(TRUSSPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TRUSSPLAN_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # Boost.Graph is header-only
find_package(CHOLMOD REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# cairo draws the charts (SVG and PNG); Debian ships no CMake package for it, only pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# cpp-httplib serves `trussplan serve`; Debian builds it as a library (with OpenSSL, zlib and
# brotli, which only its pkg-config file names).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

include(GNUInstallDirs)
add_subdirectory(core)
add_subdirectory(search)
add_subdirectory(costs)
add_subdirectory(io)
add_subdirectory(web)
add_subdirectory(apps)

if(TRUSSPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The fuzz targets (TRUSSPLAN_FUZZ) and, with the tests, their replays over the seed corpora and
# the regression inputs.
if(TRUSSPLAN_FUZZ OR TRUSSPLAN_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
if(TRUSSPLAN_PYTHON)
  add_subdirectory(python)  # after enable_testing: it registers the pytest suite
endif()
if(TRUSSPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# cmake --install build --prefix P: P/bin/trussplan, the viewer page it serves from
# P/share/trussplan/web, the shipped trusses and facility in P/share/trussplan/data.
install(DIRECTORY data/ DESTINATION "${CMAKE_INSTALL_DATADIR}/trussplan/data")
if(TRUSSPLAN_WEB_OUTPUT_DIR)
  install(DIRECTORY "${TRUSSPLAN_WEB_OUTPUT_DIR}/" DESTINATION "${CMAKE_INSTALL_DATADIR}/trussplan/web")
endif()
# cpack --config build/CPackConfig.cmake: a Debian package of the same files, its library
# dependencies found by dpkg-shlibdeps.
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "trussplan")
set(CPACK_PACKAGE_CONTACT "trussplan maintainers <trussplan@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Exact planner for the robotic assembly of tetrahedral truss structures")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The Python package (python/) is for Debian's python3; NumPy for its enumeration counts.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3, python3-numpy")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
include(CPack)
