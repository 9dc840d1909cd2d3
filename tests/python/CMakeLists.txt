# The Python package's tests: one ctest test per pytest file, run with the interpreter the
# package was built for, importing it from the build tree.
file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(f IN LISTS py_tests)
  get_filename_component(stem ${f} NAME_WE)
  add_test(NAME python_${stem}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${f}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${stem} PROPERTIES
    TIMEOUT 1200
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DODECA_CLI=$<TARGET_FILE:dodeca_cli>;DODECA_SOURCE_DIR=${PROJECT_SOURCE_DIR};DODECA_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/out;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;DODECA_BUILD_DIR=${PROJECT_BINARY_DIR};DODECA_CMAKE=${CMAKE_COMMAND};DODECA_INSTALL_PREFIX=${CMAKE_INSTALL_PREFIX};DODECA_PYTHON_INSTALL_DIR=${DODECA_PYTHON_INSTALL_DIR};DODECA_INSTALL=${DODECA_INSTALL}")
endforeach()
