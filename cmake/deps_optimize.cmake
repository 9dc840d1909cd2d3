# Third-party dependencies of dodeca_optimize (Section V): Cbc/Cgl/Osi-Clp for the mixed-integer
# model (coinor-libcbc-dev). Included by dodeca_module with DODECA_TARGET set.
pkg_check_modules(DODECA_CBC REQUIRED IMPORTED_TARGET cbc osi-clp cgl)
target_link_libraries(${DODECA_TARGET} PUBLIC PkgConfig::DODECA_CBC)
