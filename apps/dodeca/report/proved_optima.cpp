#include "proved_optima.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "cli_common.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/configuration.hpp"
#include "dodeca/optimize/certify.hpp"
#include "dodeca/render/bound_plot.hpp"

namespace dodeca::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kThreads = 2;
/// Seconds allowed to the 6-module proof (it needs about 30 s on two idle cores from its optimum).
constexpr double kSixModuleLimit = 600.0;

struct Certification {
  std::string what;
  optimize::CertifyResult result;
};

/// Program V.1 (6DOF torque, min-norm hover, wake exclusion) certified from a known vehicle, the
/// built-in that the certification or the search found best: its value is the first incumbent.
Certification from_builtin(const char* name, double time_limit) {
  const Configuration c = builtin(name);
  optimize::CertifyOptions o;
  o.modules = static_cast<int>(c.modules().size());
  o.start = c.modules();
  o.threads = kThreads;
  o.time_limit = time_limit;
  return {std::to_string(o.modules) + " modules, 6DOF, from the built-in " + name, optimize::certify(o, c.params())};
}

/// Every 4-module vehicle, 4DOF: a proof within seconds, for the quick report.
Certification four_modules() {
  optimize::CertifyOptions o;
  o.modules = 4;
  o.constraints.dof = 4;
  o.threads = kThreads;
  return {"4 modules, 4DOF, every vehicle", optimize::certify(o)};
}

std::string row(const Certification& c) {
  const auto& r = c.result;
  std::string s = "<tr><td>" + c.what + "</td><td>" + std::string(to_string(r.status)) + "</td><td>" +
                  (r.found ? fmt(r.score.value, 4) : "-") + "</td><td>" + fmt(r.bound, 4) + "</td><td>" +
                  (r.found ? fmt(100.0 * r.gap, 4) + " %" : "-") + "</td><td>" +
                  (r.bound_over_all_animals ? "all-animals bound" : "branch and bound, " + std::to_string(r.animals) + " animals") +
                  "</td><td>" + std::to_string(r.nodes) + "</td><td>" + fmt(r.seconds, 1) + "</td></tr>\n";
  return s;
}

std::vector<render::BoundPoint> curve(const optimize::CertifyResult& r) {
  constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  std::vector<render::BoundPoint> h;
  for (const auto& p : r.bound_history)
    h.push_back({p.seconds, p.has_incumbent ? p.incumbent : kUnknown, p.has_bound ? p.bound : kUnknown});
  return h;
}

}  // namespace

std::string proved_optima_html(const ReportContext& ctx) {
  std::vector<Certification> runs;
  runs.push_back(ctx.quick ? four_modules() : from_builtin("omni-6", kSixModuleLimit));
  runs.push_back(from_builtin("omni-12", kSixModuleLimit));
  std::string html =
      "<p>Proved optima (<code>dodeca optimize --method certify</code>, Program V.1 with the search's min-norm "
      "hover input and the wake exclusion; values in N m). Status optimal: no vehicle of that many modules "
      "exceeds the bound. Up to 8 modules the bound comes from the branch and bound over every lattice animal; "
      "above, from the all-animals bound, which needs no animal and is loose (status limit: the best known "
      "vehicle is not proved).</p>\n<table><tr><th>certification</th><th>status</th><th>value</th><th>bound</th>"
      "<th>gap</th><th>bound from</th><th>nodes</th><th>seconds</th></tr>\n";
  for (const auto& c : runs) html += row(c);
  html += "</table>\n";
  const Certification& proof = runs.front();
  if (!proof.result.bound_history.empty()) {
    const fs::path pic = ctx.out_dir / "optimize_certify_bound.png";
    render::BoundPlotOptions o;
    o.title = "Certification of " + proof.what + ": bound and incumbent";
    render::write_bound_plot(curve(proof.result), pic.string(), o);
    html += "<p><img src=\"" + pic.filename().string() + "\" alt=\"bound and incumbent over time\"></p>\n";
  }
  return html;
}

}  // namespace dodeca::cli
