# Third-party dependencies of dodeca_allocation (Section III):
#   Ipopt 3.11 (coinor-libipopt-dev)  Programs III.2-III.4 as smooth convex NLPs
#   CSDP (libsdp-dev)                 independent conic back-end (arrow LMIs); brings LAPACK/BLAS
#   qhull (libqhull_r)                convex hulls of reachable-set projections (Fig. 10)
#   Boost.Math (headers)              hypergeometric 1F1 of eq. (15)
# Ipopt's pkg-config flags carry its include folder (coin/) and HAVE_CSTDDEF.
dodeca_find_pkg(DODECA_IPOPT ipopt)
dodeca_find_package(Boost)
dodeca_find_package(CSDP)
dodeca_find_package(Qhull CONFIG)
target_link_libraries(${DODECA_TARGET} PRIVATE PkgConfig::DODECA_IPOPT Boost::headers CSDP::CSDP Qhull::qhull_r)
