# Third-party dependencies of dodeca_structure (included by dodeca_module with DODECA_TARGET set).
# CHOLMOD (SuiteSparse) for the sparse Cholesky factorisation of the stiffness matrix, Spectra
# (header-only) for the Lanczos eigensolvers, cairo for the deformed-shape pictures.
find_path(DODECA_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(DODECA_CHOLMOD_LIB cholmod REQUIRED)
find_library(DODECA_SUITESPARSECONFIG_LIB suitesparseconfig REQUIRED)
find_path(DODECA_SPECTRA_INCLUDE Spectra/SymEigsSolver.h REQUIRED)
pkg_check_modules(DODECA_CAIRO REQUIRED IMPORTED_TARGET cairo)
target_include_directories(${DODECA_TARGET} PUBLIC ${DODECA_CHOLMOD_INCLUDE} ${DODECA_SPECTRA_INCLUDE})
target_link_libraries(${DODECA_TARGET} PUBLIC ${DODECA_CHOLMOD_LIB} ${DODECA_SUITESPARSECONFIG_LIB}
                                              PkgConfig::DODECA_CAIRO)
