# The Python package's tests: one ctest test per pytest file, run with the interpreter the
# package was built for, importing it from the build tree.
# Under DODECA_SANITIZE the compiled module is instrumented but the interpreter is not: the ASan
# runtime must be loaded first (LD_PRELOAD), and libstdc++ with it, or ASan finds no __cxa_throw
# to forward to and aborts at the first C++ exception the bindings throw. Leak detection is off
# for these tests: CPython does not free its heap at exit, and every allocation the bindings make
# has interpreter frames on its stack, so a suppression broad enough to pass would hide the
# bindings' leaks as well. The library's own leaks are checked by the C++ suites; ASan's memory
# errors and UBSan stay on here.
set(py_sanitize_env "")
if(DODECA_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(py_sanitize_env ";LD_PRELOAD=${asan_runtime}:${cxx_runtime};ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(f IN LISTS py_tests)
  get_filename_component(stem ${f} NAME_WE)
  add_test(NAME python_${stem}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${f}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${stem} PROPERTIES
    TIMEOUT 1200
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DODECA_CLI=$<TARGET_FILE:dodeca_cli>;DODECA_SOURCE_DIR=${PROJECT_SOURCE_DIR};DODECA_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/out;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;DODECA_BUILD_DIR=${PROJECT_BINARY_DIR};DODECA_CMAKE=${CMAKE_COMMAND};DODECA_INSTALL_PREFIX=${CMAKE_INSTALL_PREFIX};DODECA_PYTHON_INSTALL_DIR=${DODECA_PYTHON_INSTALL_DIR};DODECA_INSTALL=${DODECA_INSTALL}${py_sanitize_env}")
endforeach()
