cmake_minimum_required(VERSION 3.21)
project(dodeca VERSION 0.1.0 LANGUAGES C CXX)

# dodeca: design, analysis and flight of modular Dodecacopter vehicles.
# One static library per architectural module (docs/architecture.md), combined into dodeca::dodeca.
# Used from another CMake project by find_package(dodeca) after `cmake --install`, or by
# add_subdirectory(); see docs/cpp_api.md.

# A parent project keeps its own build type and language settings; the libraries ask for C++20
# through their targets (cxx_std_20).
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (default Release)" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

# The tools around the libraries are built by default only when dodeca is the top-level project.
option(DODECA_BUILD_CLI "Build the dodeca command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(DODECA_BUILD_TESTS "Build the GoogleTest suites and the packaging tests (needs the CLI)"
       ${PROJECT_IS_TOP_LEVEL})
option(DODECA_BUILD_BENCH "Build the Google Benchmark drivers" ${PROJECT_IS_TOP_LEVEL})
option(DODECA_BUILD_EXAMPLES "Build the C++ examples of examples/cpp and run them as tests" ${PROJECT_IS_TOP_LEVEL})
option(DODECA_BUILD_PYTHON "Build the Python package dodeca (pybind11)" ${PROJECT_IS_TOP_LEVEL})
# dodeca-mpi (the island search over MPI processes) by default when Open MPI is installed.
find_package(MPI COMPONENTS CXX QUIET)
if(PROJECT_IS_TOP_LEVEL AND MPI_CXX_FOUND)
  set(dodeca_mpi_default ON)
else()
  set(dodeca_mpi_default OFF)
endif()
option(DODECA_BUILD_MPI "Build dodeca-mpi, the optimize search as MPI islands (needs the CLI and MPI)" ${dodeca_mpi_default})
option(DODECA_BUILD_FUZZ "Build the libFuzzer targets of the parsers of user input (clang only)" OFF)
option(DODECA_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(DODECA_INSTALL "Generate the install rules (headers, libraries, CLI, CMake package)" ${PROJECT_IS_TOP_LEVEL})
if(DODECA_BUILD_TESTS AND NOT DODECA_BUILD_CLI)
  message(FATAL_ERROR "DODECA_BUILD_TESTS=ON needs DODECA_BUILD_CLI=ON: the CLI and packaging tests run the dodeca tool")
endif()

add_library(dodeca_warnings INTERFACE)
target_compile_options(dodeca_warnings INTERFACE -Wall -Wextra -Wpedantic)
# The sanitizer flags, one list for the project's targets and the packaging test's consumer.
set(DODECA_SANITIZE_COMPILE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer)
set(DODECA_SANITIZE_LINK_FLAGS -fsanitize=address,undefined)
if(DODECA_SANITIZE)
  target_compile_options(dodeca_warnings INTERFACE ${DODECA_SANITIZE_COMPILE_FLAGS})
  target_link_options(dodeca_warnings INTERFACE ${DODECA_SANITIZE_LINK_FLAGS})
endif()
if(DODECA_BUILD_FUZZ)
  include(cmake/DodecaFuzz.cmake)
endif()

include(GNUInstallDirs)
list(PREPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(cmake/DodecaDependencies.cmake)
dodeca_find_package(Eigen3 3.4 NO_MODULE)
dodeca_find_package(nlohmann_json 3)
dodeca_find_package(Threads)

include(cmake/DodecaModule.cmake)

# Modules in dependency order. Each folder src/<m> holds the sources of library dodeca_<m>;
# a module whose folder has no sources yet is skipped.
dodeca_module(geometry   DEPS)
dodeca_module(config     DEPS dodeca_geometry)
dodeca_module(dynamics   DEPS dodeca_config)
dodeca_module(io         DEPS dodeca_dynamics)
dodeca_module(allocation DEPS dodeca_dynamics)
dodeca_module(structure  DEPS dodeca_config)
dodeca_module(sim        DEPS dodeca_allocation)
dodeca_module(optimize   DEPS dodeca_allocation dodeca_structure)
# render draws what the numerical modules compute (vehicles, Figs. 8-10, deformed frames, flight
# plots); it is the only module that links cairo.
dodeca_module(render     DEPS dodeca_allocation dodeca_structure dodeca_sim)
# Capability entry points shared by the CLI, the Python module and the HTTP server.
dodeca_module(api        DEPS dodeca_optimize dodeca_sim dodeca_io dodeca_render)
# The designer's HTTP server (`dodeca serve`) over the api module, and its page (web/).
dodeca_module(server     DEPS dodeca_api)

add_library(dodeca INTERFACE)
add_library(dodeca::dodeca ALIAS dodeca)
foreach(m IN LISTS DODECA_MODULES)
  target_link_libraries(dodeca INTERFACE dodeca_${m})
endforeach()

if(DODECA_BUILD_CLI)
  add_subdirectory(apps/dodeca)
endif()
if(DODECA_BUILD_CLI AND DODECA_BUILD_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_subdirectory(apps/dodeca-mpi)
endif()
if(DODECA_INSTALL)
  include(cmake/DodecaInstall.cmake)
endif()

# The interpreter of every Python use of the build (the Python package, its tests, the test
# oracles): Debian's /usr/bin/python3, the one apt's python3-numpy, python3-pytest serve, unless
# -DPython3_EXECUTABLE says otherwise.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the Python package and the tests")
endif()
if(DODECA_BUILD_PYTHON)
  find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
  add_subdirectory(python)
endif()

if(DODECA_BUILD_TESTS OR DODECA_BUILD_EXAMPLES OR DODECA_BUILD_FUZZ)
  enable_testing()
endif()
if(DODECA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(DODECA_BUILD_EXAMPLES)
  add_subdirectory(examples/cpp)
endif()
# The designer page of `dodeca serve` and its browser tests (after enable_testing).
if(DODECA_BUILD_CLI AND PROJECT_IS_TOP_LEVEL)
  add_subdirectory(web)
endif()
if(DODECA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DODECA_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
