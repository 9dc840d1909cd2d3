# Clp (COIN-OR LP) for the hover-feasibility and thrust-to-weight LPs.
dodeca_find_pkg(DODECA_CLP clp)
target_link_libraries(${DODECA_TARGET} PRIVATE PkgConfig::DODECA_CLP)
