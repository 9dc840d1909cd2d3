# Third-party dependencies of dodeca_structure (included by dodeca_module with DODECA_TARGET set).
# CHOLMOD (SuiteSparse) for the sparse Cholesky factorisation of the stiffness matrix, Spectra
# (header-only) for the Lanczos eigensolvers.
dodeca_find_package(CHOLMOD)
dodeca_find_package(spectra CONFIG)
target_link_libraries(${DODECA_TARGET} PRIVATE SuiteSparse::CHOLMOD Spectra::Spectra)
