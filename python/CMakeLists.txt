# `import trussplan` (docs/python.md): the package python/trussplan, the Python layer, around the
# compiled module trussplan._native, which calls the same engines and command library (apps/) as
# the executable. Built into build/python/trussplan, where the tests import it.

# scripts/install-deps.sh installs pybind11, pytest, NumPy, pandas and matplotlib for Debian's
# interpreter; another one earlier on PATH (pyenv, a virtual environment) would lack them.
# -DPython3_EXECUTABLE=... chooses another.
# A sanitizer or fuzzing build's module would need its runtime preloaded into the interpreter.
if(TRUSSPLAN_SANITIZE OR TRUSSPLAN_FUZZ)
  message(STATUS "trussplan Python module: not built with sanitizers or fuzzing")
  return()
endif()
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "trussplan Python module: not built (needs python3-dev and pybind11-dev)")
  return()
endif()
message(STATUS "trussplan Python module: for ${Python3_EXECUTABLE} (${Python3_VERSION})")

# The module is a shared object, so the static libraries linked into it must be position
# independent; without semantic interposition GCC still inlines across their functions, as in
# the executable.
foreach(library trussplan_core trussplan_costs trussplan_search trussplan_io trussplan_commands)
  set_target_properties(${library} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${library} PRIVATE -fno-semantic-interposition)
endforeach()

set(package_dir "${CMAKE_BINARY_DIR}/python/trussplan")
# For tests/install_test.sh: the interpreter the package was built for.
file(WRITE "${CMAKE_BINARY_DIR}/python/interpreter" "${Python3_EXECUTABLE}\n")
pybind11_add_module(trussplan_native native_module.cpp)
target_link_libraries(trussplan_native PRIVATE trussplan_commands trussplan::io trussplan::search)
set_target_properties(trussplan_native PROPERTIES OUTPUT_NAME _native
                                                  LIBRARY_OUTPUT_DIRECTORY "${package_dir}")
# The package's Python files beside the module, copied on every build (they are small).
add_custom_target(trussplan_python_package ALL
                  COMMAND "${CMAKE_COMMAND}" -E copy_directory
                          "${CMAKE_CURRENT_SOURCE_DIR}/trussplan" "${package_dir}")
add_dependencies(trussplan_native trussplan_python_package)

# Relative to the install prefix, so that `cmake --install build --prefix P` stays inside P:
# lib/python3.X/dist-packages on Debian, which its interpreter reads for the prefixes /usr and
# /usr/local alike (site-packages for other interpreters).
get_filename_component(site_name "${Python3_SITEARCH}" NAME)
set(TRUSSPLAN_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${site_name}"
    CACHE STRING "Where cmake --install puts the trussplan package (relative to the prefix)")
install(TARGETS trussplan_native LIBRARY DESTINATION "${TRUSSPLAN_PYTHON_INSTALL_DIR}/trussplan")
install(DIRECTORY trussplan/ DESTINATION "${TRUSSPLAN_PYTHON_INSTALL_DIR}/trussplan"
        PATTERN "__pycache__" EXCLUDE)

if(TRUSSPLAN_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                   "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(
    python_tests
    PROPERTIES ENVIRONMENT
               "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TRUSSPLAN_EXE=$<TARGET_FILE:trussplan>;TRUSSPLAN_DATA_DIR=${CMAKE_SOURCE_DIR}/data;MPLBACKEND=Agg"
               TIMEOUT 300)
endif()
