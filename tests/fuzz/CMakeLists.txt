# libFuzzer target of the configuration parser (DODECA_BUILD_FUZZ, clang; see cmake/DodecaFuzz.cmake).
#   config_fuzz             the fuzzer (links dodeca::config only)
#   fuzz_config_run         runs it for DODECA_FUZZ_SECONDS on a working corpus in this build folder,
#                           seeded with the committed corpus (tests/fuzz/corpus), examples/*.json and
#                           the bad-input catalogue; crashes are written here as crash-<hash>
#   test config_fuzz_seeds  every committed seed and bad input once (a ctest of the fuzz build)
set(DODECA_FUZZ_SECONDS 60 CACHE STRING "Seconds target fuzz_config_run fuzzes for")
add_executable(config_fuzz config_fuzz.cpp)
target_link_libraries(config_fuzz PRIVATE dodeca::config dodeca_warnings)
target_link_options(config_fuzz PRIVATE -fsanitize=fuzzer)

set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus ${PROJECT_SOURCE_DIR}/tests/data/bad)
file(GLOB example_seeds ${PROJECT_SOURCE_DIR}/examples/*.json)
set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_custom_target(fuzz_config_run
  COMMAND ${CMAKE_COMMAND} -E make_directory ${work}
  COMMAND ${CMAKE_COMMAND} -E copy ${example_seeds} ${work}
  COMMAND $<TARGET_FILE:config_fuzz> -max_total_time=${DODECA_FUZZ_SECONDS} -max_len=4096 ${work} ${seeds}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  DEPENDS config_fuzz
  USES_TERMINAL
  COMMENT "Fuzzing the configuration parser for ${DODECA_FUZZ_SECONDS} s")
add_test(NAME config_fuzz_seeds COMMAND config_fuzz -runs=0 ${seeds})
