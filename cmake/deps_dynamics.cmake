# Clp (COIN-OR LP) for the hover-feasibility and thrust-to-weight LPs.
pkg_check_modules(DODECA_CLP REQUIRED IMPORTED_TARGET clp)
target_link_libraries(${DODECA_TARGET} PUBLIC PkgConfig::DODECA_CLP)
