# A parent project that adds the dodeca source tree with add_subdirectory() and its own build type
# (configured by the test packaging_subproject with -DCMAKE_BUILD_TYPE=Debug). Configuring fails
# (FATAL_ERROR) unless dodeca, as a subproject:
#   - keeps the parent's build type, in its own folder too;
#   - creates only its libraries (dodeca, dodeca_<module>, dodeca_warnings): no CLI, tests,
#     benchmarks, examples or fuzz target, and registers no test;
#   - builds every library as position-independent code;
#   - gives a parent target a usable dodeca::dodeca (generation fails if its link interface names
#     an imported target the parent's folder cannot see).
cmake_minimum_required(VERSION 3.21)
project(dodeca_parent LANGUAGES C CXX)
if(NOT DEFINED DODECA_SOURCE_DIR)
  message(FATAL_ERROR "pass -DDODECA_SOURCE_DIR=<dodeca source tree>")
endif()
set(parent_build_type "${CMAKE_BUILD_TYPE}")

add_subdirectory(${DODECA_SOURCE_DIR} dodeca)

add_executable(parent_tool parent_tool.cpp)
target_link_libraries(parent_tool PRIVATE dodeca::dodeca)

if(NOT CMAKE_BUILD_TYPE STREQUAL parent_build_type)
  message(FATAL_ERROR "the parent's build type changed from '${parent_build_type}' to '${CMAKE_BUILD_TYPE}'")
endif()
get_directory_property(sub_build_type DIRECTORY ${DODECA_SOURCE_DIR} DEFINITION CMAKE_BUILD_TYPE)
if(NOT sub_build_type STREQUAL parent_build_type)
  message(FATAL_ERROR "dodeca's folder builds as '${sub_build_type}', not the parent's '${parent_build_type}'")
endif()

# Every target and test defined in dodeca's folders.
function(collect_targets dir out_targets out_tests)
  get_directory_property(targets DIRECTORY ${dir} BUILDSYSTEM_TARGETS)
  get_directory_property(tests DIRECTORY ${dir} TESTS)
  get_directory_property(subdirs DIRECTORY ${dir} SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    collect_targets(${sub} sub_targets sub_tests)
    list(APPEND targets ${sub_targets})
    list(APPEND tests ${sub_tests})
  endforeach()
  set(${out_targets} ${targets} PARENT_SCOPE)
  set(${out_tests} ${tests} PARENT_SCOPE)
endfunction()
collect_targets(${DODECA_SOURCE_DIR} targets tests)

set(expected dodeca dodeca_warnings)
foreach(m IN LISTS DODECA_MODULES)
  list(APPEND expected dodeca_${m})
  get_target_property(pic dodeca_${m} POSITION_INDEPENDENT_CODE)
  if(NOT pic)
    message(FATAL_ERROR "dodeca_${m} is not built as position-independent code")
  endif()
endforeach()
set(unexpected ${targets})
list(REMOVE_ITEM unexpected ${expected})
if(unexpected)
  message(FATAL_ERROR "as a subproject dodeca creates targets beyond its libraries: ${unexpected}")
endif()
if(tests)
  message(FATAL_ERROR "as a subproject dodeca registers tests: ${tests}")
endif()
list(LENGTH DODECA_MODULES n)
message(STATUS "dodeca as a subproject: ${n} libraries (${DODECA_MODULES}), build type ${sub_build_type}, "
               "no other target")
