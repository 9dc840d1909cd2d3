# dodeca_io: liburdfdom validates the URDF export (parse_urdf), tinygltf (Debian's shared library)
# reloads the glTF export (parse_gltf), libsdformat 12 loads the SDF export (parse_sdf).
dodeca_find_pkg(DODECA_URDFDOM urdfdom)
dodeca_find_package(TinyGLTF CONFIG)
dodeca_require(sdformat12 libsdformat-dev)
target_link_libraries(${DODECA_TARGET} PRIVATE PkgConfig::DODECA_URDFDOM TinyGLTF::TinyGLTF sdformat12::sdformat12)
