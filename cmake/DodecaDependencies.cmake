# Third-party dependencies, found once for the build and once more by the installed
# dodecaConfig.cmake. Every search goes through one of the two macros below, which find the
# dependency now (REQUIRED) and record the same search for the package configuration file, so a
# dependency added to a cmake/deps_<module>.cmake is found again by consumers with no further edit.
#
#   dodeca_find_package(<find_package arguments>)   e.g. dodeca_find_package(Boost)
#   dodeca_find_pkg(<prefix> <pkg-config modules>)    imported target PkgConfig::<prefix>
#
# Libraries found by path (find_library) are wrapped in imported targets by small find modules in
# this folder (Find<Name>.cmake), installed next to the configuration file: an exported target
# then names `CSDP::CSDP`, never /usr/lib/..., and the consumer's own search supplies the path.

# Imported targets are visible only in the folder that created them and below. Make the ones a
# search created here global, so that a parent project (add_subdirectory) can link dodeca's static
# libraries, whose link interface names them.
function(_dodeca_promote_imported_targets before)
  get_property(after DIRECTORY PROPERTY IMPORTED_TARGETS)
  foreach(t IN LISTS after)
    if(NOT t IN_LIST before)
      get_target_property(global ${t} IMPORTED_GLOBAL)
      if(NOT global)
        set_target_properties(${t} PROPERTIES IMPORTED_GLOBAL TRUE)
      endif()
    endif()
  endforeach()
endfunction()

# Appends one line to the dependency block of dodecaConfig.cmake (each distinct line once).
function(_dodeca_record_dependency line)
  get_property(lines GLOBAL PROPERTY DODECA_CONFIG_DEPENDENCIES)
  if(NOT line IN_LIST lines)
    set_property(GLOBAL APPEND PROPERTY DODECA_CONFIG_DEPENDENCIES "${line}")
  endif()
endfunction()

macro(dodeca_find_package name)
  get_property(_dodeca_before DIRECTORY PROPERTY IMPORTED_TARGETS)
  find_package(${name} ${ARGN} REQUIRED)
  _dodeca_promote_imported_targets("${_dodeca_before}")
  string(REPLACE ";" " " _dodeca_args "${name};${ARGN}")
  string(STRIP "${_dodeca_args}" _dodeca_args)
  _dodeca_record_dependency("find_dependency(${_dodeca_args})")
  unset(_dodeca_args)
  unset(_dodeca_before)
endmacro()

macro(dodeca_find_pkg prefix)
  dodeca_find_package(PkgConfig)
  pkg_check_modules(${prefix} REQUIRED IMPORTED_TARGET GLOBAL ${ARGN})
  string(REPLACE ";" " " _dodeca_args "${prefix};${ARGN}")
  _dodeca_record_dependency("_dodeca_find_pkg(${_dodeca_args})")
  unset(_dodeca_args)
endmacro()

# The recorded lines, one per line, for configure_package_config_file.
function(dodeca_config_dependencies out)
  get_property(lines GLOBAL PROPERTY DODECA_CONFIG_DEPENDENCIES)
  list(JOIN lines "\n" text)
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# dodeca_require(<package> <Debian package> [find_package arguments]): dodeca_find_package, but a
# build without the package stops with a message naming the Debian package that provides it.
macro(dodeca_require name debian)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "dodeca needs ${name}: install Debian's ${debian} (scripts/install-deps.sh installs "
                        "every package the build needs)")
  endif()
  dodeca_find_package(${name} ${ARGN})
endmacro()
