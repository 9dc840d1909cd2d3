# The programs that consume the C allocator export (`dodeca export --format c`) in the tests and the
# benchmark: the host C compiler, the bare-metal Arm cross tools (Debian gcc-arm-none-eabi,
# libnewlib-arm-none-eabi) and the Cortex-M7 board model (qemu-system-arm). Sets
# DODECA_C_ALLOCATOR_TOOLS, the compile definitions that name them (a missing tool is named
# <tool>-NOTFOUND, and the test that needs it says so).
find_program(DODECA_ARM_CC arm-none-eabi-gcc)
find_program(DODECA_ARM_SIZE arm-none-eabi-size)
find_program(DODECA_ARM_NM arm-none-eabi-nm)
find_program(DODECA_QEMU_ARM qemu-system-arm)
find_program(DODECA_HOST_NM nm)
set(DODECA_C_ALLOCATOR_TOOLS
    DODECA_HOST_CC="${CMAKE_C_COMPILER}"
    DODECA_HOST_NM="${DODECA_HOST_NM}"
    DODECA_ARM_CC="${DODECA_ARM_CC}"
    DODECA_ARM_SIZE="${DODECA_ARM_SIZE}"
    DODECA_ARM_NM="${DODECA_ARM_NM}"
    DODECA_QEMU_ARM="${DODECA_QEMU_ARM}")
