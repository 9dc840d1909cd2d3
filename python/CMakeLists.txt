# The Python package `dodeca`: the compiled module dodeca._dodeca (src/*.cpp, one file per
# capability over the library's entry points) and the package's __init__.py, laid out in
# <build>/python/dodeca so that PYTHONPATH=<build>/python imports it, and installed into the
# site-packages of the interpreter found (DODECA_PYTHON_INSTALL_DIR, relative to the prefix).

find_package(pybind11 2.6 CONFIG REQUIRED)
find_package(pybind11_json CONFIG REQUIRED)

# Docstrings: the `///` comments of the headers the module exposes, as string constants.
set(doc_headers
    ${PROJECT_SOURCE_DIR}/include/dodeca/cancel.hpp
    ${PROJECT_SOURCE_DIR}/include/dodeca/status.hpp
    ${PROJECT_SOURCE_DIR}/include/dodeca/config/builtins.hpp
    ${PROJECT_SOURCE_DIR}/include/dodeca/config/config_io.hpp
    ${PROJECT_SOURCE_DIR}/include/dodeca/config/configuration.hpp
    ${PROJECT_SOURCE_DIR}/include/dodeca/geometry/rotor_directions.hpp
    ${PROJECT_SOURCE_DIR}/include/dodeca/dynamics/vehicle_model.hpp
    ${PROJECT_SOURCE_DIR}/include/dodeca/structure/indicators.hpp
    ${PROJECT_SOURCE_DIR}/include/dodeca/sim/simulator.hpp
    ${PROJECT_SOURCE_DIR}/include/dodeca/optimize/malloc_tuning.hpp)
file(GLOB api_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/dodeca/api/*.hpp)
list(APPEND doc_headers ${api_headers})
set(doc_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${doc_dir}/docstrings.hpp
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/docstrings.py ${doc_dir}/docstrings.hpp ${doc_headers}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/docstrings.py ${doc_headers}
  COMMENT "Python docstrings from the library's doc comments"
  VERBATIM)

file(GLOB py_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(dodeca_python MODULE ${py_srcs} ${doc_dir}/docstrings.hpp)
target_include_directories(dodeca_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${doc_dir})
target_link_libraries(dodeca_python PRIVATE dodeca::dodeca pybind11_json dodeca_warnings)
target_compile_definitions(dodeca_python PRIVATE DODECA_VERSION="${PROJECT_VERSION}")
set(pkg_dir ${PROJECT_BINARY_DIR}/python/dodeca)
set_target_properties(dodeca_python PROPERTIES OUTPUT_NAME _dodeca LIBRARY_OUTPUT_DIRECTORY ${pkg_dir})

# The package's Python files, copied next to the module.
file(GLOB pkg_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dodeca/*.py)
foreach(f IN LISTS pkg_files)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${pkg_dir}/${name} COPYONLY)
endforeach()

# Where the interpreter looks for packages under the install prefix: Debian's python3 reads
# <prefix>/lib/python3.X/dist-packages (e.g. /usr/local/lib/python3.11/dist-packages, on its
# sys.path for the default prefix /usr/local); other interpreters their posix_prefix scheme.
if(NOT DEFINED DODECA_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig\nv = sysconfig.get_config_var('py_version_short')\nif 'deb_system' in sysconfig.get_scheme_names():\n    print(f'lib/python{v}/dist-packages')\nelse:\n    print(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip('/'))"
    OUTPUT_VARIABLE py_site OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  set(DODECA_PYTHON_INSTALL_DIR ${py_site} CACHE STRING "Install folder of the Python package, relative to the prefix")
endif()
if(DODECA_INSTALL)
  install(TARGETS dodeca_python LIBRARY DESTINATION ${DODECA_PYTHON_INSTALL_DIR}/dodeca COMPONENT python)
  install(FILES ${pkg_files} DESTINATION ${DODECA_PYTHON_INSTALL_DIR}/dodeca COMPONENT python)
endif()
