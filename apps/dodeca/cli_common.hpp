#pragma once
/// @file Helpers shared by the CLI verbs: JSON conversion of Eigen types, option groups, tables.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dodeca/api/config_source.hpp"
#include "dodeca/cancel.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/tolerances.hpp"
#include "dodeca/types.hpp"

namespace dodeca::cli {

/// CONFIG plus module-parameter overrides shared by every verb that takes a configuration.
using ConfigArgs = api::ConfigSource;

/// Adds the CONFIG positional and --set to `cmd`.
void add_config_args(CLI::App* cmd, ConfigArgs& args);

/// For an unsigned option (seeds): refuses a negative value, which CLI11 would wrap to 2^64 - 1.
[[nodiscard]] CLI::Validator non_negative_integer();

/// Loads CONFIG (built-in or file) and applies overrides. @throws InputError.
Configuration load_config_args(const ConfigArgs& args);

/// The token every long-running verb passes to the library: Ctrl-C (SIGINT) requests it once the
/// handler is installed; a second Ctrl-C ends the process at once. A verb that never asks for the
/// token is ended by the first Ctrl-C (the default action).
[[nodiscard]] const CancelToken& interrupt_token();
/// Installs the SIGINT handler that requests interrupt_token() (async-signal-safe: it only stores
/// to a lock-free atomic and restores the default action).
void install_interrupt_handler();

/// Prints `j` as one JSON object on stdout (the --json contract).
void print_json(const nlohmann::json& j);

/// A plain-text table with aligned columns.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void add_row(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  [[nodiscard]] std::string str() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// Escapes &, <, > and " for HTML text and attribute values (report sections).
std::string html_escape(const std::string& s);

/// Fixed-point formatting with `digits` decimals.
std::string fmt(double v, int digits = 3);

/// A progress callback for long library calls: prints "label: 37% (1234 of 3333 unit)" on one
/// stderr line, refreshed at most every 0.5 s, starting once the call has run 1 s (quick calls stay
/// quiet), and ends the line at 100 %.
std::function<void(std::uint64_t, std::uint64_t)> stderr_progress(std::string label, std::string unit);

}  // namespace dodeca::cli
