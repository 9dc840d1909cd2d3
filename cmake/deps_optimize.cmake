# Third-party dependencies of dodeca_optimize (Section V): Cbc/Cgl/Osi-Clp for the mixed-integer
# model (coinor-libcbc-dev); NLopt's L-BFGS for the allocation rows of the certified bound
# (libnlopt-dev). Included by dodeca_module with DODECA_TARGET set.
dodeca_find_pkg(DODECA_CBC cbc osi-clp cgl)
dodeca_find_pkg(DODECA_NLOPT nlopt)
target_link_libraries(${DODECA_TARGET} PRIVATE PkgConfig::DODECA_CBC PkgConfig::DODECA_NLOPT)
