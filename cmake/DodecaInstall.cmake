# Install rules: public headers, every module library of DODECA_MODULES and the umbrella target
# dodeca (exported as dodeca::<module> and dodeca::dodeca), and the package files
# <libdir>/cmake/dodeca/{dodecaConfig,dodecaConfigVersion,dodecaTargets}.cmake with the find modules
# the configuration uses. A module added with dodeca_module() is installed with no edit here.
include(CMakePackageConfigHelpers)
set(DODECA_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dodeca)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/dodeca DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(_dodeca_install_targets dodeca)
foreach(m IN LISTS DODECA_MODULES)
  list(APPEND _dodeca_install_targets dodeca_${m})
endforeach()
install(TARGETS ${_dodeca_install_targets} EXPORT dodecaTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT dodecaTargets NAMESPACE dodeca:: DESTINATION ${DODECA_CMAKE_INSTALL_DIR})

dodeca_config_dependencies(DODECA_CONFIG_DEPENDENCIES)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dodecaConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/dodecaConfig.cmake
                              INSTALL_DESTINATION ${DODECA_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dodecaConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
file(GLOB _dodeca_find_modules ${PROJECT_SOURCE_DIR}/cmake/Find*.cmake)
install(FILES ${PROJECT_BINARY_DIR}/dodecaConfig.cmake ${PROJECT_BINARY_DIR}/dodecaConfigVersion.cmake
              ${_dodeca_find_modules}
        DESTINATION ${DODECA_CMAKE_INSTALL_DIR})
