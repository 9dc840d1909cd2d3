cmake_minimum_required(VERSION 3.20)
project(dodeca VERSION 0.1.0 LANGUAGES C CXX)

# dodeca: design, analysis and flight of modular Dodecacopter vehicles.
# One static library per architectural module (docs/architecture.md), combined into dodeca::dodeca.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DODECA_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(DODECA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DODECA_BUILD_BENCH "Build the Google Benchmark drivers" ON)

add_library(dodeca_warnings INTERFACE)
target_compile_options(dodeca_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(DODECA_SANITIZE)
  target_compile_options(dodeca_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(dodeca_warnings INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

include(cmake/DodecaModule.cmake)

# Modules in dependency order. Each folder src/<m> holds the sources of library dodeca_<m>;
# a module whose folder has no sources yet is skipped.
dodeca_module(geometry   DEPS)
dodeca_module(config     DEPS dodeca_geometry)
dodeca_module(dynamics   DEPS dodeca_config)
dodeca_module(io         DEPS dodeca_dynamics)
dodeca_module(render     DEPS dodeca_dynamics)
dodeca_module(allocation DEPS dodeca_dynamics)
dodeca_module(structure  DEPS dodeca_config)
dodeca_module(sim        DEPS dodeca_allocation)
dodeca_module(optimize   DEPS dodeca_allocation dodeca_structure)
# Capability entry points shared by the CLI, the Python module and the HTTP server.
dodeca_module(api        DEPS dodeca_optimize dodeca_sim dodeca_io dodeca_render)

add_library(dodeca INTERFACE)
add_library(dodeca::dodeca ALIAS dodeca)
foreach(m IN LISTS DODECA_MODULES)
  target_link_libraries(dodeca INTERFACE dodeca_${m})
endforeach()

add_subdirectory(apps/dodeca)

if(DODECA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DODECA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
