# Third-party dependencies of dodeca_render: cairo (SVG and PNG surfaces of every picture, PNG
# read-back in tests). The only module that links cairo.
dodeca_find_pkg(DODECA_CAIRO cairo)
target_link_libraries(${DODECA_TARGET} PRIVATE PkgConfig::DODECA_CAIRO)
