# Third-party dependencies of dodeca_allocation (Section III):
#   Ipopt 3.11 (coinor-libipopt-dev)  Programs III.2-III.4 as smooth convex NLPs
#   CSDP (libsdp-dev)                 independent conic back-end (arrow LMIs)
#   qhull (libqhull_r)                convex hulls of reachable-set projections (Fig. 10)
#   cairo                             pictures of Figs. 8-10
#   Boost.Math (headers)              hypergeometric 1F1 of eq. (15)
pkg_check_modules(DODECA_IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(DODECA_CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Boost REQUIRED)
find_library(DODECA_CSDP_LIB NAMES sdp REQUIRED)
find_library(DODECA_QHULL_R_LIB NAMES qhull_r REQUIRED)
find_package(LAPACK REQUIRED)
find_package(BLAS REQUIRED)
target_include_directories(${DODECA_TARGET} PRIVATE /usr/include/coin)
target_compile_definitions(${DODECA_TARGET} PRIVATE HAVE_CSTDDEF)
target_link_libraries(${DODECA_TARGET} PUBLIC PkgConfig::DODECA_IPOPT PkgConfig::DODECA_CAIRO Boost::headers
                      ${DODECA_CSDP_LIB} ${DODECA_QHULL_R_LIB} ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES} m)
