# One GoogleTest executable per module: tests/<module>/*_test.cpp -> dodeca_<module>_tests; and
# two that link every module: cli (runs the dodeca tool) and exports (reads every export back with
# the program that consumes it: MuJoCo, liburdfdom, libsdformat, lua5.4, check_urdf, ign sdf).
find_package(GTest REQUIRED)
include(GoogleTest)
set(DODECA_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
include(${PROJECT_SOURCE_DIR}/cmake/DodecaCAllocatorTools.cmake)
foreach(m IN LISTS DODECA_MODULES ITEMS cli exports)
  file(GLOB tsrcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/*_test.cpp)
  if(NOT tsrcs)
    continue()
  endif()
  set(t dodeca_${m}_tests)
  add_executable(${t} ${tsrcs})
  # A module's tests link only that module (and what it depends on), so work in progress in
  # another module cannot break them; the CLI tests link everything. A module's third-party
  # libraries are private to it, so its (white-box) tests link them too, e.g. to read back a PNG.
  if(NOT m STREQUAL "cli" AND TARGET dodeca_${m})
    get_target_property(module_libs dodeca_${m} LINK_LIBRARIES)
    list(FILTER module_libs EXCLUDE REGEX "^\\$<")  # $<BUILD_INTERFACE:dodeca_warnings>, linked below
    target_link_libraries(${t} PRIVATE dodeca_${m} ${module_libs})
  else()
    target_link_libraries(${t} PRIVATE dodeca::dodeca)
  endif()
  if(m STREQUAL "exports")
    target_link_libraries(${t} PRIVATE mujoco::mujoco sdformat12::sdformat12 PkgConfig::DODECA_URDFDOM)
    # The C allocator's consumers: the host C compiler, and the Cortex-M7 cross tools and board
    # model (scripts/install-deps.sh installs them).
    target_compile_definitions(${t} PRIVATE ${DODECA_C_ALLOCATOR_TOOLS})
  endif()
  target_link_libraries(${t} PRIVATE GTest::gtest GTest::gtest_main GTest::gmock dodeca_warnings)
  # White-box tests include a module's private headers from src/, e.g. "optimize/mip/model.hpp".
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${t} PRIVATE DODECA_TEST_DATA="${DODECA_TEST_DATA}"
                                          DODECA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                          DODECA_CLI="$<TARGET_FILE:dodeca_cli>")
  if(m STREQUAL "cli")
    add_dependencies(${t} dodeca_cli)
  endif()
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# dodeca-mpi under mpirun (2 ranks, oversubscribed, allowed as root for CI containers).
if(TARGET dodeca_mpi)
  file(GLOB mpi_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*_test.cpp)
  add_executable(dodeca_mpi_tests ${mpi_srcs})
  target_include_directories(dodeca_mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  target_link_libraries(dodeca_mpi_tests PRIVATE dodeca::dodeca GTest::gtest GTest::gtest_main dodeca_warnings)
  target_compile_definitions(dodeca_mpi_tests PRIVATE DODECA_CLI="$<TARGET_FILE:dodeca_cli>"
                                                      DODECA_MPI_CLI="$<TARGET_FILE:dodeca_mpi>"
                                                      DODECA_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(dodeca_mpi_tests dodeca_mpi dodeca_cli)
  gtest_discover_tests(dodeca_mpi_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

# Packaging: install this build into an emptied prefix inside the build tree, configure and build
# the consumer project tests/packaging against it, run it and compare with the installed tool
# (check_consumer.py); compile every installed header alone against it (tests/packaging/headers);
# and configure a parent project that adds this tree as a subproject.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(pkg_dir ${CMAKE_CURRENT_BINARY_DIR}/packaging)
set(pkg_prefix ${pkg_dir}/prefix)
set(pkg_consumer ${pkg_dir}/consumer)
set(pkg_headers ${pkg_dir}/headers)
set(pkg_cmake_args -G ${CMAKE_GENERATOR} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                   -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER})
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND pkg_cmake_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
if(DODECA_SANITIZE)
  # The installed libraries are instrumented: a consumer must be compiled and linked with the same
  # sanitizers. Linking is not enough: under ASan Eigen allocates with its own aligned malloc
  # (__SANITIZE_ADDRESS__), so an Eigen destructor inlined into uninstrumented code frees a
  # pointer malloc never returned.
  list(JOIN DODECA_SANITIZE_COMPILE_FLAGS " " consumer_cxx_flags)
  list(JOIN DODECA_SANITIZE_LINK_FLAGS " " consumer_link_flags)
  list(APPEND pkg_cmake_args "-DCMAKE_CXX_FLAGS=${consumer_cxx_flags}" "-DCMAKE_EXE_LINKER_FLAGS=${consumer_link_flags}")
endif()
# Emptied first: `cmake --install` never removes a header the tree no longer has.
add_test(NAME packaging_clean_prefix COMMAND ${CMAKE_COMMAND} -E rm -rf ${pkg_prefix})
add_test(NAME packaging_install COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${pkg_prefix})
add_test(NAME packaging_consumer_configure
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/packaging -B ${pkg_consumer} ${pkg_cmake_args}
                 -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${pkg_prefix}
                 -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
add_test(NAME packaging_consumer_build COMMAND ${CMAKE_COMMAND} --build ${pkg_consumer})
add_test(NAME packaging_consumer_run
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/packaging/check_consumer.py
                 --consumer ${pkg_consumer}/dodeca_consumer --cli ${pkg_prefix}/${CMAKE_INSTALL_BINDIR}/dodeca
                 --cache ${pkg_consumer}/CMakeCache.txt --prefix ${pkg_prefix} --workdir ${pkg_dir})
set_tests_properties(packaging_clean_prefix PROPERTIES FIXTURES_SETUP empty_prefix)
set_tests_properties(packaging_install PROPERTIES FIXTURES_REQUIRED empty_prefix FIXTURES_SETUP dodeca_prefix)
set_tests_properties(packaging_consumer_configure PROPERTIES FIXTURES_REQUIRED dodeca_prefix
                                                             FIXTURES_SETUP consumer_configured)
set_tests_properties(packaging_consumer_build PROPERTIES FIXTURES_REQUIRED consumer_configured
                                                         FIXTURES_SETUP consumer_built)
set_tests_properties(packaging_consumer_run PROPERTIES FIXTURES_REQUIRED "dodeca_prefix;consumer_built")
add_test(NAME packaging_headers_configure
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/packaging/headers -B ${pkg_headers} ${pkg_cmake_args}
                 -DCMAKE_PREFIX_PATH=${pkg_prefix}
                 -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
add_test(NAME packaging_headers_build COMMAND ${CMAKE_COMMAND} --build ${pkg_headers})
set_tests_properties(packaging_headers_configure PROPERTIES FIXTURES_REQUIRED dodeca_prefix
                                                            FIXTURES_SETUP headers_configured)
set_tests_properties(packaging_headers_build PROPERTIES FIXTURES_REQUIRED "dodeca_prefix;headers_configured")
add_test(NAME packaging_subproject
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/packaging/subproject -B ${pkg_dir}/subproject
                 ${pkg_cmake_args} -DCMAKE_BUILD_TYPE=Debug -DDODECA_SOURCE_DIR=${PROJECT_SOURCE_DIR})
set_tests_properties(packaging_clean_prefix packaging_install packaging_consumer_configure packaging_consumer_build
                     packaging_consumer_run packaging_headers_configure packaging_subproject
                     PROPERTIES LABELS packaging TIMEOUT 600)
# About 80 translation units, each parsing Eigen, compiled one at a time beside the other tests.
set_tests_properties(packaging_headers_build PROPERTIES LABELS packaging TIMEOUT 1800)

# The architecture (docs/architecture.md): every include of src/, include/, tests/, python/, apps/,
# bench/ and examples/ is one the DEPS of the dodeca_module() calls allow, the library's namespaces
# follow its folders, and no function of src/, apps/ or python/src/ is over 120 lines; each checker
# also finds the violations planted in a generated tree.
foreach(check module_graph namespaces function_length)
  set(script ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_${check}.py)
  add_test(NAME architecture_${check} COMMAND ${Python3_EXECUTABLE} ${script} --source ${PROJECT_SOURCE_DIR})
  add_test(NAME architecture_${check}_self_test COMMAND ${Python3_EXECUTABLE} ${script} --self-test)
  set_tests_properties(architecture_${check} architecture_${check}_self_test
                       PROPERTIES LABELS architecture TIMEOUT 60)
endforeach()

# The server's tests talk HTTP with cpp-httplib's client and start the CLI (`dodeca serve`).
if(TARGET dodeca_server_tests)
  target_link_libraries(dodeca_server_tests PRIVATE PkgConfig::DODECA_HTTPLIB)
  add_dependencies(dodeca_server_tests dodeca_cli)
endif()

# The Python package (python/): pytest files, driven by ctest.
if(TARGET dodeca_python)
  add_subdirectory(python)
endif()
