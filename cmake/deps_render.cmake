# Third-party dependencies of dodeca_render: cairo (SVG and PNG surfaces, PNG read-back in tests).
pkg_check_modules(DODECA_CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(${DODECA_TARGET} PUBLIC PkgConfig::DODECA_CAIRO)
