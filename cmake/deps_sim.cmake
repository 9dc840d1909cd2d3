# dodeca_sim: cairo for the fig. 18-style plots (src/sim/plots.cpp).
dodeca_find_pkg(DODECA_CAIRO cairo)
target_link_libraries(${DODECA_TARGET} PRIVATE PkgConfig::DODECA_CAIRO)
