# dodeca_sim: MuJoCo (Debian's libmujoco) is the `mujoco` flight engine and loads the MJCF export.
dodeca_require(mujoco libmujoco-dev CONFIG)
target_link_libraries(${DODECA_TARGET} PRIVATE mujoco::mujoco)
