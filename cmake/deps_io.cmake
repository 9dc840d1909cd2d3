# dodeca_io: liburdfdom validates the URDF export (parse_urdf), tinygltf (Debian's shared library)
# reloads the glTF export (parse_gltf).
dodeca_find_pkg(DODECA_URDFDOM urdfdom)
dodeca_find_package(TinyGLTF CONFIG)
target_link_libraries(${DODECA_TARGET} PRIVATE PkgConfig::DODECA_URDFDOM TinyGLTF::TinyGLTF)
