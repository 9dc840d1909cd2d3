# Google Benchmark drivers: bench/*_bench.cpp, one executable each.
find_package(benchmark REQUIRED)
file(GLOB bsrcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src IN LISTS bsrcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dodeca::dodeca benchmark::benchmark dodeca_warnings)
  # Baseline scripts beside the drivers (__FILE__ is relative under ccache's CCACHE_BASEDIR).
  target_compile_definitions(${name} PRIVATE DODECA_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
# The designer's latency benchmark is an HTTP client of the server.
if(TARGET designer_bench)
  target_link_libraries(designer_bench PRIVATE PkgConfig::DODECA_HTTPLIB)
endif()
# The C allocator export's benchmark builds the generated code (host gcc, dlopen) and runs it on the
# Cortex-M7 board model, with the tests' harness (tests/exports/c_allocator/).
if(TARGET c_allocator_bench)
  include(${PROJECT_SOURCE_DIR}/cmake/DodecaCAllocatorTools.cmake)
  target_compile_definitions(c_allocator_bench PRIVATE ${DODECA_C_ALLOCATOR_TOOLS} DODECA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(c_allocator_bench PRIVATE ${CMAKE_DL_LIBS})
endif()
