// dodeca: the command-line front end. A thin layer: parse -> options -> library -> print.
// Each verb lives in commands/<verb>.cpp and registers itself (command_registry.hpp).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/optimize/malloc_tuning.hpp"
#include "dodeca/status.hpp"

int main(int argc, char** argv) {
  using dodeca::ExitCode;
  // The solvers free and re-allocate workspaces at a high rate; keep those pages mapped.
  (void)dodeca::optimize::tune_allocator_for_solvers();
  CLI::App app{
      "dodeca: design, analyse and fly modular multirotor vehicles built from dodecahedron-shaped rotor modules.\n"
      "CONFIG is a built-in name (see `dodeca list`) or a configuration file (JSON, format dodeca-config v1).\n"
      "Every verb prints a human-readable summary, or one JSON object with --json.\n"
      "Exit codes: 0 success, 2 bad input, 3 infeasible or unsolvable request, 4 solver failure or limit, "
      "130 interrupted (Ctrl-C; partial output written)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "dodeca 0.1.0");
  ExitCode code = ExitCode::kOk;
  auto& registry = dodeca::cli::command_registry();
  std::sort(registry.begin(), registry.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& entry : registry) entry.setup(app, &code);
  dodeca::cli::install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : static_cast<int>(ExitCode::kBadInput);
  } catch (const dodeca::InputError& e) {
    std::cerr << "dodeca: error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const dodeca::InfeasibleError& e) {
    std::cerr << "dodeca: infeasible: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kInfeasible);
  } catch (const dodeca::SolverError& e) {
    std::cerr << "dodeca: solver failure: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kSolverFailure);
  } catch (const std::exception& e) {
    std::cerr << "dodeca: internal error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kSolverFailure);
  }
  return static_cast<int>(code);
}
