# One GoogleTest executable per module: tests/<module>/*_test.cpp -> dodeca_<module>_tests.
find_package(GTest REQUIRED)
include(GoogleTest)
set(DODECA_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
foreach(m IN LISTS DODECA_MODULES ITEMS cli)
  file(GLOB tsrcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/*_test.cpp)
  if(NOT tsrcs)
    continue()
  endif()
  set(t dodeca_${m}_tests)
  add_executable(${t} ${tsrcs})
  # A module's tests link only that module (and what it depends on), so work in progress in
  # another module cannot break them; the CLI tests link everything.
  if(NOT m STREQUAL "cli" AND TARGET dodeca_${m})
    set(lib dodeca_${m})
  else()
    set(lib dodeca::dodeca)
  endif()
  target_link_libraries(${t} PRIVATE ${lib} GTest::gtest GTest::gtest_main GTest::gmock dodeca_warnings)
  target_compile_definitions(${t} PRIVATE DODECA_TEST_DATA="${DODECA_TEST_DATA}"
                                          DODECA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                          DODECA_CLI="$<TARGET_FILE:dodeca_cli>")
  if(m STREQUAL "cli")
    add_dependencies(${t} dodeca_cli)
  endif()
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
