# libFuzzer targets (DODECA_BUILD_FUZZ, clang; see cmake/DodecaFuzz.cmake), one per parser of user input:
#   config_fuzz     the configuration loader from text (config_from_text; links dodeca::config only)
#   override_fuzz   the --set KEY=VALUE override parser (api::apply_overrides)
#   evaluate_fuzz   the HTTP API's POST /api/evaluate body (server::evaluate_body, no socket)
# Target fuzz_<name>_run runs one for DODECA_FUZZ_SECONDS on a working corpus in this build folder,
# seeded with its committed corpus (scripts/fuzz-config.sh runs each in turn). Crashes are written
# here as crash-<hash>. Test <name>_seeds runs every committed seed once (a ctest of the fuzz build).
set(DODECA_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz_<name>_run fuzzes for")

file(GLOB example_seeds ${PROJECT_SOURCE_DIR}/examples/*.json)
set(config_seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus ${PROJECT_SOURCE_DIR}/tests/data/bad)
set(override_seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus-override)
set(evaluate_seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus-evaluate ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(config_libs dodeca::config)
set(evaluate_libs dodeca::server)
# The override parser needs only the config module: its three api sources are compiled in, so that
# `TARGETS="config override"` builds no module above config (a fraction of the full clang build).
set(override_libs dodeca::config)
set(override_extra ${PROJECT_SOURCE_DIR}/src/api/config_source.cpp ${PROJECT_SOURCE_DIR}/src/api/limits.cpp
                   ${PROJECT_SOURCE_DIR}/src/api/json.cpp)

foreach(name config override evaluate)
  add_executable(${name}_fuzz ${name}_fuzz.cpp ${${name}_extra})
  target_link_libraries(${name}_fuzz PRIVATE ${${name}_libs} dodeca_warnings)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name}-work)
  add_custom_target(fuzz_${name}_run
    COMMAND ${CMAKE_COMMAND} -E make_directory ${work}
    COMMAND ${CMAKE_COMMAND} -E copy ${example_seeds} ${work}
    COMMAND $<TARGET_FILE:${name}_fuzz> -max_total_time=${DODECA_FUZZ_SECONDS} -max_len=4096 -timeout=30
            -print_final_stats=1 ${work} ${${name}_seeds}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    DEPENDS ${name}_fuzz
    USES_TERMINAL
    COMMENT "Fuzzing ${name} for ${DODECA_FUZZ_SECONDS} s")
  add_test(NAME ${name}_fuzz_seeds COMMAND ${name}_fuzz -runs=0 ${${name}_seeds})
endforeach()
