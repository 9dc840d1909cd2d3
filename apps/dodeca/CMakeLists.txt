# The dodeca CLI: main.cpp + one file per verb in commands/ + report sections in report/.
# Verbs and report sections register themselves (see command_registry.hpp), so adding one is
# adding a file.
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_executable(dodeca_cli ${cli_srcs})
set_target_properties(dodeca_cli PROPERTIES OUTPUT_NAME dodeca RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(dodeca_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodeca_cli PRIVATE dodeca::dodeca dodeca_warnings)
if(DODECA_INSTALL)
  install(TARGETS dodeca_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
