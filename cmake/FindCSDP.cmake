# FindCSDP: the CSDP semidefinite programming library (Debian libsdp-dev, library `sdp`).
# Defines the imported target CSDP::CSDP. The headers are included as <csdp/declarations.h>
# (they include their siblings as <csdp/...>), so the include directory is the parent of csdp/;
# they carry their own extern "C" guards and need no macro (BIT64 only changes the index
# arithmetic of the inline ijtok macros). The library calls LAPACK and BLAS, which a static
# libsdp.a does not bring along, so the target links them.
if(TARGET CSDP::CSDP)
  set(CSDP_FOUND TRUE)
  return()
endif()

find_path(CSDP_INCLUDE_DIR csdp/declarations.h)
find_library(CSDP_LIBRARY sdp)
find_package(LAPACK QUIET)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CSDP REQUIRED_VARS CSDP_LIBRARY CSDP_INCLUDE_DIR LAPACK_FOUND)
mark_as_advanced(CSDP_INCLUDE_DIR CSDP_LIBRARY)

if(CSDP_FOUND)
  add_library(CSDP::CSDP UNKNOWN IMPORTED)
  set_target_properties(CSDP::CSDP PROPERTIES
    IMPORTED_LOCATION "${CSDP_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CSDP_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "LAPACK::LAPACK;m")
endif()
