#pragma once
/// @file Self-registering CLI verbs and report sections.
///
/// A verb is one file in commands/: it defines a setup function that adds a CLI11 subcommand and
/// its callback, and registers it with DODECA_REGISTER_COMMAND. The callback returns an ExitCode;
/// exceptions are mapped by main(): InputError -> 2, InfeasibleError -> 3, SolverError -> 4.
///
/// A report section is one file in report/: a function that appends HTML (and writes its pictures
/// into the output folder), registered with DODECA_REGISTER_REPORT_SECTION and an order key.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "dodeca/status.hpp"

namespace dodeca::cli {

/// Adds one subcommand to `app`. The subcommand's callback must store its exit code in `*code`.
using CommandSetup = std::function<void(CLI::App& app, ExitCode* code)>;

struct CommandEntry {
  std::string name;
  CommandSetup setup;
};

std::vector<CommandEntry>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, CommandSetup setup) {
    command_registry().push_back({std::move(name), std::move(setup)});
  }
};

/// What a report section gets: the output folder (pictures go there, referenced relatively) and
/// the names of the configurations to cover.
struct ReportContext {
  std::filesystem::path out_dir;
  std::vector<std::string> configs;
  bool quick = false;  ///< smaller sweeps / shorter simulations (tests)
};

/// Appends the section's HTML to `html`. Throws on failure (the report says which section failed).
using ReportSection = std::function<void(const ReportContext& ctx, std::ostream& html)>;

struct ReportEntry {
  int order;           ///< sections appear by ascending order (10 overview, 20 allocation, ...)
  std::string title;
  ReportSection write;
};

std::vector<ReportEntry>& report_registry();

struct ReportRegistrar {
  ReportRegistrar(int order, std::string title, ReportSection write) {
    report_registry().push_back({order, std::move(title), std::move(write)});
  }
};

}  // namespace dodeca::cli

#define DODECA_CAT_(a, b) a##b
#define DODECA_CAT(a, b) DODECA_CAT_(a, b)
#define DODECA_REGISTER_COMMAND(name, setup) \
  static ::dodeca::cli::CommandRegistrar DODECA_CAT(dodeca_cmd_, __LINE__){name, setup}
#define DODECA_REGISTER_REPORT_SECTION(order, title, fn) \
  static ::dodeca::cli::ReportRegistrar DODECA_CAT(dodeca_report_, __LINE__){order, title, fn}
