# Third-party dependencies of dodeca_optimize (Section V): Cbc/Cgl/Osi-Clp for the mixed-integer
# model (coinor-libcbc-dev). Included by dodeca_module with DODECA_TARGET set.
dodeca_find_pkg(DODECA_CBC cbc osi-clp cgl)
target_link_libraries(${DODECA_TARGET} PRIVATE PkgConfig::DODECA_CBC)
