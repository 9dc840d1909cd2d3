# Third-party dependencies of dodeca_structure (included by dodeca_module with DODECA_TARGET set).
# CHOLMOD (SuiteSparse) for the sparse Cholesky factorisation of the stiffness matrix, Spectra
# (header-only) for the Lanczos eigensolvers, cairo for the deformed-shape pictures.
dodeca_find_package(CHOLMOD)
dodeca_find_package(spectra CONFIG)
dodeca_find_pkg(DODECA_CAIRO cairo)
target_link_libraries(${DODECA_TARGET} PRIVATE SuiteSparse::CHOLMOD Spectra::Spectra PkgConfig::DODECA_CAIRO)
