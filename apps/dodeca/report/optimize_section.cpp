// Report section "Configuration optimisation" (order 50): Program V.1 (12 modules, 6DOF, largest
// torque ball) by the annealing search, beside the built-in omni-12 (the best configuration found
// for Program V.1, examples/omni-12-optimized.json), each re-checked by the allocation library
// (Ipopt, Program III.3), with pictures of both.

#include <cmath>
#include <filesystem>
#include <ostream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/optimize/search.hpp"
#include "dodeca/render/vehicle_render.hpp"

namespace dodeca::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kModules = 12;
constexpr long long kQuickIterations = 300;
constexpr long long kFullIterations = 1000000;  // the time limit ends the full run
constexpr int kThreads = 2;
constexpr double kQuickTimeLimit = 20.0;
constexpr double kFullTimeLimit = 10.0;  // the budget for n = 12
constexpr int kPictureWidthPx = 640;

std::string row(const std::string& what, const optimize::Score& s, const optimize::Verification& v,
                const std::string& status, double seconds) {
  std::string r = "<tr><td>" + what + "</td><td>";
  r += s.feasible ? fmt(s.value, 4) : "infeasible (" + s.reason + ")";
  r += "</td><td>" + (v.valid ? fmt(v.value, 4) : "-") + "</td><td>" + std::to_string(v.wake_violations) +
       "</td><td>" + status + "</td><td>" + (seconds > 0 ? fmt(seconds, 1) : "-") + "</td></tr>\n";
  return r;
}

void write(const ReportContext& ctx, std::ostream& html) {
  optimize::SearchOptions o;
  o.modules = kModules;
  o.constraints.dof = 6;
  o.threads = kThreads;
  o.iterations = ctx.quick ? kQuickIterations : kFullIterations;
  o.time_limit = ctx.quick ? kQuickTimeLimit : kFullTimeLimit;
  o.seed = 1;
  const optimize::SearchResult r = optimize::search(o);
  const ModuleParams params;
  html << "<p>Program V.1: 12 modules, 6DOF, maximise the radius of the largest torque ball around hover "
          "(Program III.3 with Q = S<sub>torque</sub>, u<sup>h</sup> = M<sub>tt</sub><sup>+</sup> t<sup>h</sup>), "
          "with wake exclusion (eq. 38, docs/optimize.md). Search: simulated annealing, "
       << o.threads << " threads, seed " << o.seed << ", "
       << (ctx.quick ? std::to_string(o.iterations) + " iterations per thread (quick mode)"
                     : "a " + fmt(o.time_limit, 0) + " s time limit")
       << ". Values in N m; the recheck column is the allocation library's Ipopt solution of Program III.3 for "
          "the same configuration. The heuristic search proves no bound; the MIP "
          "(<code>dodeca optimize --method mip</code>) gives one, see docs/optimize.md.</p>\n";
  html << "<table><tr><th>configuration</th><th>torque authority</th><th>recheck</th><th>wake pairs</th>"
          "<th>status</th><th>seconds</th></tr>\n";
  if (!r.best.empty()) {
    const auto v = optimize::verify(r.best, params, optimize::Objective::kTorque, o.constraints);
    html << row("search result", r.score, v, to_string(r.status), r.seconds);
  } else {
    html << "<tr><td>search result</td><td colspan=5>" << r.message << "</td></tr>\n";
  }
  const Configuration omni = builtin("omni-12");
  {
    const auto sc = optimize::score(omni.modules(), omni.params(), optimize::Objective::kTorque, o.constraints);
    const auto v = optimize::verify(omni.modules(), omni.params(), optimize::Objective::kTorque, o.constraints);
    html << row("built-in omni-12 (best found)", sc, v, "built-in", 0.0);
  }
  html << "</table>\n";
  render::RenderOptions ro;
  ro.width_px = kPictureWidthPx;
  ro.title = "built-in omni-12: best Program V.1 configuration found";
  const fs::path best_pic = ctx.out_dir / "optimize_omni12_iso.png";
  render::render_vehicle(omni, ro, best_pic.string());
  html << "<p><img src=\"" << best_pic.filename().string() << "\" alt=\"built-in omni-12\">";
  if (!r.best.empty()) {
    const Configuration c = Configuration::create("optimized-12", r.best, params);
    ro.title = "this run's search result";
    const fs::path pic = ctx.out_dir / "optimize_v1_iso.png";
    render::render_vehicle(c, ro, pic.string());
    html << " <img src=\"" << pic.filename().string() << "\" alt=\"search result of this run\">";
  }
  html << "</p>\n";
}

DODECA_REGISTER_REPORT_SECTION(50, "Configuration optimisation (Section V)", write);

}  // namespace
}  // namespace dodeca::cli
