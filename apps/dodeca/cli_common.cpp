#include "cli_common.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <cmath>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/tolerances.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {

void add_config_args(CLI::App* cmd, ConfigArgs& args) {
  cmd->add_option("CONFIG", args.config, "built-in name (see `dodeca list`) or configuration file (JSON)")->required();
  cmd->add_option("--set", args.overrides,
                  "override a module parameter, KEY=VALUE (keys of the file's \"module\" object, e.g. "
                  "mass_kg=2.1, u_max=0.9, tube.wall_m=0.0015, preset=prototype); repeatable");
  cmd->add_option("--rotor-tolerance", args.rotor_tol_deg,
                  "angle (deg) within which a file's rotor direction is matched to H")
      ->default_val(tol::kRotorMatchDeg);
}

CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](std::string& v) {
        const auto first = v.find_first_not_of(" \t");
        return first != std::string::npos && v[first] == '-'
                   ? v + " is out of range (allowed 0 to 18446744073709551615)"
                   : std::string();
      },
      "UINT", "non-negative integer");
}

Configuration load_config_args(const ConfigArgs& args) { return api::load(args); }

namespace {
const CancelToken& the_token() {
  static const CancelToken token;
  return token;
}
std::atomic<bool>* g_interrupt_flag = nullptr;
/// Set once the running verb has taken the token (it stops cleanly when asked). The verbs that do
/// not are short, and a Ctrl-C must never be swallowed: for them the first one ends the process.
std::atomic<bool> g_cooperative{false};
static_assert(std::atomic<bool>::is_always_lock_free, "read in a signal handler");
extern "C" void on_sigint(int) {
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process
  if (!g_cooperative.load(std::memory_order_relaxed)) {
    std::raise(SIGINT);  // the default action, as if no handler had been installed
    return;
  }
  if (g_interrupt_flag) g_interrupt_flag->store(true, std::memory_order_relaxed);
}
}  // namespace

const CancelToken& interrupt_token() {
  g_cooperative.store(true, std::memory_order_relaxed);
  return the_token();
}

void install_interrupt_handler() {
  g_interrupt_flag = the_token().flag();
  std::signal(SIGINT, on_sigint);
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

std::string Table::str() const {
  std::vector<std::size_t> w(header_.size(), 0);
  for (std::size_t c = 0; c < header_.size(); ++c) w[c] = header_[c].size();
  for (const auto& r : rows_)
    for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], r[c].size());
  std::ostringstream s;
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t c = 0; c < w.size(); ++c) {
      const std::string cell = c < r.size() ? r[c] : "";
      s << (c ? "  " : "") << std::left << std::setw(static_cast<int>(w[c])) << cell;
    }
    s << "\n";
  };
  line(header_);
  std::size_t total = 0;
  for (auto x : w) total += x + 2;
  s << std::string(total > 2 ? total - 2 : 0, '-') << "\n";
  for (const auto& r : rows_) line(r);
  return s.str();
}

std::string html_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::function<void(std::uint64_t, std::uint64_t)> stderr_progress(std::string label, std::string unit) {
  using Clock = std::chrono::steady_clock;
  struct State {
    Clock::time_point start = Clock::now();
    Clock::time_point last{};
    bool shown = false;
    bool ended = false;
  };
  auto st = std::make_shared<State>();
  return [st, label = std::move(label), unit = std::move(unit)](std::uint64_t done, std::uint64_t total) {
    const auto now = Clock::now();
    const bool finished = total > 0 && done >= total;
    if (st->ended || (!finished && now - st->start < std::chrono::seconds(1))) return;
    if (finished && !st->shown) return;  // quick: never shown
    if (!finished && st->shown && now - st->last < std::chrono::milliseconds(500)) return;
    const double pct = total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 0.0;
    std::cerr << "\r" << label << ": " << std::fixed << std::setprecision(0) << pct << "% (" << done << " of " << total
              << " " << unit << ")" << std::flush;
    st->shown = true;
    st->last = now;
    if (finished) {
      std::cerr << "\n";
      st->ended = true;
    }
  };
}

}  // namespace dodeca::cli
