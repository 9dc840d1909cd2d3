# Third-party dependencies of dodeca_render: cairo (SVG and PNG surfaces, PNG read-back in tests).
dodeca_find_pkg(DODECA_CAIRO cairo)
target_link_libraries(${DODECA_TARGET} PRIVATE PkgConfig::DODECA_CAIRO)
