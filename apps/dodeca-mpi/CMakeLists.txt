# dodeca-mpi: the optimize verb of the CLI (its sources, only that verb registered) over MPI
# (island search, shared certify). A separate executable, so that the dodeca CLI does not link MPI.
set(cli_dir ${PROJECT_SOURCE_DIR}/apps/dodeca)
add_executable(dodeca_mpi main.cpp certify_peers_mpi.cpp ${cli_dir}/cli_common.cpp ${cli_dir}/command_registry.cpp
                          ${cli_dir}/commands/optimize.cpp)
set_target_properties(dodeca_mpi PROPERTIES OUTPUT_NAME dodeca-mpi RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(dodeca_mpi PRIVATE ${cli_dir})
# MPI first: Ipopt pulls in MUMPS's sequential MPI stubs (libdmumps_seq defines MPI_Init), which
# would otherwise be found first.
target_link_libraries(dodeca_mpi PRIVATE MPI::MPI_CXX dodeca::dodeca dodeca_warnings)
if(DODECA_INSTALL)
  install(TARGETS dodeca_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
