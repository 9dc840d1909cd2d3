# dodeca_module(<name> DEPS <targets...>)
# Creates static library dodeca_<name> (alias and exported name dodeca::<name>) from
# src/<name>/*.cpp (globbed, so adding a file needs no CMake edit), public headers in include/.
# Extra third-party dependencies of a module are found and linked in cmake/deps_<name>.cmake if
# that file exists (it sees the target as DODECA_TARGET and finds packages with the macros of
# DodecaDependencies.cmake, so the installed package configuration finds them again). They are
# linked PRIVATE: the public headers include only Eigen and nlohmann_json.
# The module list DODECA_MODULES drives the umbrella target, the tests and the install rules.
set(DODECA_MODULES "" CACHE INTERNAL "")
function(dodeca_module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  set(tgt dodeca_${name})
  add_library(${tgt} STATIC ${srcs})
  add_library(dodeca::${name} ALIAS ${tgt})
  # PIC: the Python module (a shared object) links these static libraries.
  set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${tgt} PUBLIC cxx_std_20)
  target_include_directories(${tgt} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${tgt} PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
                                       PRIVATE $<BUILD_INTERFACE:dodeca_warnings>)
  foreach(d IN LISTS ARG_DEPS)
    if(TARGET ${d})
      target_link_libraries(${tgt} PUBLIC ${d})
    endif()
  endforeach()
  set(DODECA_TARGET ${tgt})
  if(EXISTS ${PROJECT_SOURCE_DIR}/cmake/deps_${name}.cmake)
    include(${PROJECT_SOURCE_DIR}/cmake/deps_${name}.cmake)
  endif()
  set(DODECA_MODULES ${DODECA_MODULES} ${name} CACHE INTERNAL "")
endfunction()
