# DODECA_BUILD_FUZZ: libFuzzer needs clang (Debian clang + libclang-rt-dev). The libraries are built
# with coverage instrumentation (-fsanitize=fuzzer-no-link) and AddressSanitizer/UBSan so the fuzz
# target (tests/fuzz) sees their branches and their memory errors; only the target links libFuzzer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DODECA_BUILD_FUZZ=ON needs clang++ (libFuzzer); CMAKE_CXX_COMPILER is "
                      "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}. Configure a separate build folder with "
                      "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang (`make fuzz` does).")
endif()
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS -fsanitize=fuzzer)
check_cxx_source_compiles("#include <cstddef>
#include <cstdint>
extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }" DODECA_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT DODECA_HAVE_LIBFUZZER)
  message(FATAL_ERROR "DODECA_BUILD_FUZZ=ON: ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer "
                      "(Debian package libclang-rt-dev missing?)")
endif()
target_compile_options(dodeca_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
target_link_options(dodeca_warnings INTERFACE ${DODECA_SANITIZE_LINK_FLAGS})
