# Every installed header compiles on its own: one translation unit per header under the installed
# include/dodeca/, each including its header alone (twice, so a missing #pragma once fails too),
# compiled against find_package(dodeca) and dodeca::dodeca, with nothing else on the include path.
# Configured and built by the packaging tests (tests/CMakeLists.txt) against the prefix that
# `cmake --install` filled; by hand:
#   cmake -S tests/packaging/headers -B /tmp/headers -DCMAKE_PREFIX_PATH=<prefix> && cmake --build /tmp/headers
cmake_minimum_required(VERSION 3.21)
project(dodeca_headers LANGUAGES CXX)

find_package(dodeca 0.1 CONFIG REQUIRED)

# The installed include folder, as the package's targets name it.
get_target_property(include_dirs dodeca::geometry INTERFACE_INCLUDE_DIRECTORIES)
set(include_dir "")
foreach(d IN LISTS include_dirs)
  if(EXISTS ${d}/dodeca/types.hpp)
    set(include_dir ${d})
  endif()
endforeach()
if(NOT include_dir)
  message(FATAL_ERROR "no include folder with dodeca/types.hpp among dodeca::geometry's: ${include_dirs}")
endif()

file(GLOB_RECURSE headers RELATIVE ${include_dir} ${include_dir}/dodeca/*.hpp)
list(SORT headers)
list(LENGTH headers n)
if(n EQUAL 0)
  message(FATAL_ERROR "no headers under ${include_dir}/dodeca")
endif()

# One source per header, named after its path: dodeca/optimize/mip.hpp -> optimize__mip.cpp.
set(tus "")
foreach(h IN LISTS headers)
  string(REGEX REPLACE "^dodeca/" "" stem ${h})
  string(REGEX REPLACE "\\.hpp$" "" stem ${stem})
  string(REPLACE "/" "__" stem ${stem})
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/tu/${stem}.cpp)
  file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"${h}\"\n#include \"${h}\"\n" @ONLY)
  list(APPEND tus ${tu})
endforeach()
message(STATUS "dodeca ${dodeca_VERSION}: ${n} installed headers under ${include_dir}")

add_library(dodeca_headers OBJECT ${tus})
target_link_libraries(dodeca_headers PRIVATE dodeca::dodeca)
