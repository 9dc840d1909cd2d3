# dodeca_sim: cairo for the fig. 18-style plots (src/sim/plots.cpp).
pkg_check_modules(DODECA_CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(${DODECA_TARGET} PUBLIC PkgConfig::DODECA_CAIRO)
