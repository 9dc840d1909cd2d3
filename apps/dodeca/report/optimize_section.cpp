// Report section "Configuration optimisation" (order 50): Program V.1 (12 modules, 6DOF, largest
// torque ball) by the annealing search, beside the built-in omni-12 (the best configuration found
// for Program V.1, examples/omni-12-optimized.json), each re-checked by the allocation library
// (Ipopt, Program III.3), with pictures of both; the MIP and the certified branch and bound
// against exhaustive enumeration on small cases, and the proved optima with the course of a proof.

#include <cmath>
#include <filesystem>
#include <ostream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "proved_optima.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/certify.hpp"
#include "dodeca/optimize/enumerate.hpp"
#include "dodeca/optimize/mip.hpp"
#include "dodeca/api/optimize.hpp"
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
constexpr double kFullTimeLimit = 10.0;  // the documented 10 s budget for n = 12
constexpr int kPictureWidthPx = 640;
constexpr double kMipTimeLimit = 20.0;
constexpr long long kCertifyEnumerationCandidates = 100'000'000;  // 161 × 20⁴ × 2⁴ = 25.8 M fit

/// The mixed-integer model against exhaustive enumeration on a restricted case (the
/// validation case of docs/optimize.md): the hexarotor ring with rotors among the three 41.8° directions, 6DOF, uniform
/// hover input. One table row.
std::string mip_row() {
  const std::vector<LatticePoint> ring{{0, 0, 0}, {1, -1, 0}, {2, -1, -1}, {2, 0, -2}, {1, 1, -2}, {0, 1, -1}};
  std::vector<int> tilted;
  for (const auto& d : geometry::rotor_directions())
    if (d.tilt_group == 1) tilted.push_back(d.index);
  optimize::EnumerationOptions e;
  e.modules = 6;
  e.positions = ring;
  e.constraints.dof = 6;
  e.constraints.wake = false;
  e.constraints.hover = optimize::HoverMode::kUniform;
  e.constraints.allowed_rotors = tilted;
  const optimize::EnumerationResult en = optimize::enumerate(e);
  optimize::MipOptions m;
  m.modules = 6;
  m.sites = ring;
  m.fixed_positions = true;
  m.constraints = e.constraints;
  m.time_limit = kMipTimeLimit;
  const optimize::MipResult mr = optimize::solve_mip(m);
  std::string r = "<tr><td>6-module ring, 41.8&deg; rotors, 6DOF, uniform u<sup>h</sup></td><td>";
  r += en.found ? fmt(en.score.value, 4) + " (" + std::to_string(en.candidates) + " candidates, " +
                      std::to_string(en.feasible) + " feasible, " + fmt(en.seconds, 2) + " s)"
                : std::string("none feasible");
  r += "</td><td>" + std::string(to_string(mr.status)) + "</td><td>" + (mr.found ? fmt(mr.score.value, 4) : "-") +
       "</td><td>" + fmt(mr.bound, 4) + "</td><td>" + fmt(100.0 * mr.gap, 2) + " %</td><td>" +
       std::to_string(mr.nodes) + "</td><td>" + fmt(mr.seconds, 2) + "</td></tr>\n";
  return r;
}

/// The certified branch and bound against exhaustive enumeration over every 4-module animal,
/// rotor and spin (4DOF, min-norm hover input, wake exclusion). One table row.
std::string certify_row() {
  optimize::EnumerationOptions e;
  e.modules = 4;
  e.constraints.dof = 4;
  e.max_candidates = kCertifyEnumerationCandidates;
  const optimize::EnumerationResult en = optimize::enumerate(e);
  optimize::CertifyOptions c;
  c.modules = 4;
  c.constraints = e.constraints;
  c.threads = kThreads;
  const optimize::CertifyResult cr = optimize::certify(c);
  std::string r = "<tr><td>every 4-module vehicle, 4DOF, min-norm u<sup>h</sup></td><td>";
  r += en.found ? fmt(en.score.value, 4) + " (" + std::to_string(en.candidates) + " candidates, " + fmt(en.seconds, 2) + " s)"
                : std::string("none feasible");
  r += "</td><td>" + std::string(to_string(cr.status)) + "</td><td>" + (cr.found ? fmt(cr.score.value, 4) : "-") +
       "</td><td>" + fmt(cr.bound, 4) + "</td><td>" + fmt(100.0 * cr.gap, 4) + " %</td><td>" + std::to_string(cr.nodes) +
       "</td><td>" + fmt(cr.seconds, 2) + "</td></tr>\n";
  return r;
}

std::string row(const std::string& what, const optimize::Score& s, const optimize::Verification& v,
                const std::string& status, double seconds) {
  std::string r = "<tr><td>" + what + "</td><td>";
  r += s.feasible ? fmt(s.value, 4) : "infeasible (" + s.reason + ")";
  r += "</td><td>" + (v.valid ? fmt(v.value, 4) : "-") + "</td><td>" + std::to_string(v.wake_violations) +
       "</td><td>" + status + "</td><td>" + (seconds > 0 ? fmt(seconds, 1) : "-") + "</td></tr>\n";
  return r;
}

void write(const ReportContext& ctx, std::ostream& html) {
  api::OptimizeRequest q;
  q.modules = kModules;
  q.dof = 6;
  q.threads = kThreads;
  q.iterations = ctx.quick ? kQuickIterations : kFullIterations;
  q.time_limit = ctx.quick ? kQuickTimeLimit : kFullTimeLimit;
  q.seed = 1;
  std::optional<api::OptimizeReport> run;
  std::string failure;
  try {
    run = api::optimize(q);
  } catch (const std::exception& e) {  // nothing found: the row says why, the section goes on
    failure = e.what();
  }
  const optimize::Constraints constraints;  // the request's: 6DOF, wake exclusion, min-norm hover
  const ModuleParams params;
  html << "<p>Program V.1: 12 modules, 6DOF, maximise the radius of the largest torque ball around hover "
          "(Program III.3 with Q = S<sub>torque</sub>, u<sup>h</sup> = M<sub>tt</sub><sup>+</sup> t<sup>h</sup>), "
          "with wake exclusion (eq. 38, docs/optimize.md). Search: simulated annealing, "
       << q.threads << " threads, seed " << q.seed << ", "
       << (ctx.quick ? std::to_string(q.iterations) + " iterations per thread (quick mode)"
                     : "a " + fmt(q.time_limit, 0) + " s time limit")
       << ". Values in N m; the recheck column is the allocation library's Ipopt solution of Program III.3 for "
          "the same configuration. The heuristic search proves no bound; the MIP "
          "(<code>dodeca optimize --method mip</code>) gives one, see docs/optimize.md.</p>\n";
  html << "<table><tr><th>configuration</th><th>torque authority</th><th>recheck</th><th>wake pairs</th>"
          "<th>status</th><th>seconds</th></tr>\n";
  if (run && !run->best.empty()) {
    html << row("search result", run->score, run->recheck.verification, to_string(run->status), run->seconds);
  } else {
    html << "<tr><td>search result</td><td colspan=5>" << html_escape(run ? run->message : failure) << "</td></tr>\n";
  }
  const Configuration omni = builtin("omni-12");
  {
    const auto sc = optimize::score(omni.modules(), omni.params(), optimize::Objective::kTorque, constraints);
    const auto v = optimize::verify(omni.modules(), omni.params(), optimize::Objective::kTorque, constraints);
    html << row("built-in omni-12 (best found)", sc, v, "built-in", 0.0);
  }
  html << "</table>\n";
  // The structural constraint (eqs. 40–44): the frames' deflection under their hover loads.
  html << "<p>Hover deflection &#8214;K<sup>+</sup>c&#8214;<sub>2</sub> (eqs. 40&ndash;44; c the hover load at "
          "u<sup>h</sup> = M<sub>tt</sub><sup>+</sup> t<sup>h</sup>, all 6 DOF of every joint): built-in omni-12 "
       << fmt(optimize::hover_deflection(omni.modules(), omni.params(), optimize::HoverMode::kMinNorm), 4) << " m";
  if (run && !run->best.empty())
    html << ", this run's result "
         << fmt(optimize::hover_deflection(run->best, params, optimize::HoverMode::kMinNorm), 4) << " m";
  html << ". The authority optimum is a soft cantilever; <code>dodeca optimize --max-hover-deflection M</code> "
          "bounds it in the search and in the MIP (docs/optimize.md).</p>\n";
  html << "<p>The mixed-integer model (Sections V.A&ndash;V.E, Cbc with tangent cuts for the cones in one branch "
          "and bound) against exhaustive enumeration on a restricted case; values in N m. For n = 12 its bound is "
          "loose (docs/optimize.md).</p>\n<table><tr><th>case</th><th>enumeration</th><th>MIP status</th>"
          "<th>MIP value</th><th>bound</th><th>gap</th><th>nodes</th><th>seconds</th></tr>\n"
       << mip_row() << "</table>\n";
  html << "<p>The certified branch and bound (<code>dodeca optimize --method certify</code>: every lattice animal, "
          "rotor and spin, partial candidates cut off by a bound on the attainable set, complete ones scored "
          "exactly) against exhaustive enumeration "
          "(docs/optimize.md).</p>\n<table><tr><th>case</th><th>enumeration</th><th>status</th><th>value</th>"
          "<th>bound</th><th>gap</th><th>nodes</th><th>seconds</th></tr>\n"
       << certify_row() << "</table>\n";
  html << proved_optima_html(ctx);
  render::RenderOptions ro;
  ro.width_px = kPictureWidthPx;
  ro.title = "built-in omni-12: best Program V.1 configuration found";
  const fs::path best_pic = ctx.out_dir / "optimize_omni12_iso.png";
  render::render_vehicle(omni, ro, best_pic.string());
  html << "<p><img src=\"" << best_pic.filename().string() << "\" alt=\"built-in omni-12\">";
  if (run && run->config) {
    const Configuration& c = *run->config;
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
