# C++ examples (DODECA_BUILD_EXAMPLES): each is built against dodeca::dodeca and run as a test whose
# output check_examples.py checks (invariants and optimality, and the tool's JSON for a built-in).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(example build_vehicle compare_allocation)
  add_executable(example_${example} ${example}.cpp)
  target_link_libraries(example_${example} PRIVATE dodeca::dodeca dodeca_warnings)
  set_target_properties(example_${example} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
endforeach()
set(check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_examples.py)
if(TARGET dodeca_cli)
  set(cli_arg --cli $<TARGET_FILE:dodeca_cli>)
endif()
add_test(NAME example_build_vehicle COMMAND ${check} build_vehicle $<TARGET_FILE:example_build_vehicle> ${cli_arg})
add_test(NAME example_compare_allocation
         COMMAND ${check} compare_allocation $<TARGET_FILE:example_compare_allocation>)
set_tests_properties(example_build_vehicle example_compare_allocation PROPERTIES LABELS examples TIMEOUT 300)
