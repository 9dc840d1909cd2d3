# dodeca_io: liburdfdom validates the URDF export (parse_urdf), tinygltf (Debian's shared library)
# reloads the glTF export (parse_gltf).
pkg_check_modules(DODECA_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_library(DODECA_TINYGLTF_LIB tinygltf REQUIRED)
target_link_libraries(${DODECA_TARGET} PUBLIC PkgConfig::DODECA_URDFDOM ${DODECA_TINYGLTF_LIB})
