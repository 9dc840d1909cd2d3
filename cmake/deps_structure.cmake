# Third-party dependencies of dodeca_structure (included by dodeca_module with DODECA_TARGET set).
# CHOLMOD (SuiteSparse) for the sparse Cholesky factorisation of the stiffness matrix, Spectra
# (header-only) for the Lanczos eigensolvers.
dodeca_find_package(CHOLMOD)
dodeca_find_package(spectra CONFIG)
# OpenBLAS for the dense kernels of CHOLMOD's supernodal factorisation and multi-RHS solves (the
# reference BLAS is ~10x slower there): linked explicitly so that it provides the BLAS symbols
# whatever the system's libblas.so.3 alternative points to.
set(BLA_VENDOR OpenBLAS)
dodeca_find_package(BLAS)
target_link_libraries(${DODECA_TARGET} PRIVATE SuiteSparse::CHOLMOD Spectra::Spectra BLAS::BLAS)
