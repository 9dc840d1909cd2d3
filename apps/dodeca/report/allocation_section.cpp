// Report section 20: control allocation (Section III) per built-in, and Figs. 8-10 for omni-12.

#include <cmath>
#include <sstream>

#include "command_registry.hpp"
#include "dodeca/allocation/allocate.hpp"
#include "dodeca/allocation/sweep.hpp"
#include "dodeca/render/sweep_plots.hpp"
#include "dodeca/allocation/zonotope.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/status.hpp"

namespace dodeca::cli {
namespace {

std::string cell(double v) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

void authority_row(std::ostream& html, const std::string& label, const allocation::Authority& a, double radius,
                   double power) {
  html << "<tr><td>" << label << "</td>";
  for (double v : a.radius) html << "<td>" << cell(v) << "</td>";
  html << "<td>" << cell(radius) << "</td><td>" << cell(power) << "</td></tr>\n";
}

void write_section(const ReportContext& ctx, std::ostream& html) {
  html << "<p>Proper allocation matrices (Fact III.1) by M<sub>tt</sub><sup>+</sup>, Program III.2 (sphere), "
          "Program III.3 with Q<sub>1</sub> (ellipse, s = 1) and Program III.4 (power). Authority = radius of the "
          "largest feasible ball of each subspace around hover (N for thrust, N m for torque; 0 = the vehicle "
          "cannot produce that subspace). The row <em>T</em> is the exact authority of the global reachable set "
          "(ideal real-time allocation). Power: max over modules of E|u|<sup>1.5</sup> (units of the power at "
          "u = 1).</p>\n";
  std::vector<std::string> names = ctx.configs;
  if (names.empty())
    for (const auto& b : builtin_list()) names.push_back(b.name);
  for (const auto& name : names) {
    html << "<h3>" << name << "</h3>\n";
    allocation::PreparedProblem p;
    try {
      p = allocation::prepare(allocation::make_problem(load_config(name)));
    } catch (const std::exception& e) {
      html << "<p>not analysed: " << e.what() << "</p>\n";
      continue;
    }
    html << "<p>DOF " << p.rank << ", " << p.n() << " modules.</p>\n<table border=\"1\" cellspacing=\"0\" "
         << "cellpadding=\"3\"><tr><th>method</th>";
    for (const char* s : allocation::subspace_names()) html << "<th>" << s << "</th>";
    html << "<th>radius</th><th>max avg power</th></tr>\n";
    for (auto m : {allocation::Method::kPinv, allocation::Method::kSphere, allocation::Method::kEllipse,
                   allocation::Method::kPower}) {
      allocation::AllocateOptions o;
      o.method = m;
      const allocation::AllocationSummary s = allocation::allocate(p, o);
      std::string label = allocation::to_string(m);
      if (s.result.status != SolveStatus::kOptimal) label += std::string(" (") + to_string(s.result.status) + ")";
      authority_row(html, label, s.authority, s.radius, s.max_avg_power);
    }
    const allocation::GlobalAuthority g = allocation::global_authority(p);
    if (g.status == SolveStatus::kOptimal) authority_row(html, "T (global)", g.authority, g.sphere_radius, NAN);
    html << "</table>\n";
  }
  // Figures 8-10 for omni-12.
  const auto dir = ctx.out_dir / "allocation_omni-12";
  allocation::SweepOptions so;
  so.points = ctx.quick ? 5 : 41;
  const allocation::PreparedProblem p = allocation::prepare(allocation::make_problem(builtin("omni-12")));
  const allocation::SweepData d = allocation::allocation_sweep(p, so);
  allocation::write_sweep(d, dir);
  dodeca::render::write_sweep_pictures(d, dir, "omni-12");
  html << "<h3>omni-12: Figs. 8-10</h3>\n"
       << "<p><img src=\"allocation_omni-12/fig8_authority.svg\" alt=\"Fig. 8\"></p>\n"
       << "<p><img src=\"allocation_omni-12/fig9_power.svg\" alt=\"Fig. 9\"></p>\n"
       << "<p><img src=\"allocation_omni-12/fig10_reachable.png\" alt=\"Fig. 10\"></p>\n"
       << "<p>Data: <a href=\"allocation_omni-12/fig8_authority.csv\">fig8_authority.csv</a>, "
       << "<a href=\"allocation_omni-12/fig9_power.csv\">fig9_power.csv</a>, "
       << "<a href=\"allocation_omni-12/fig10_sets.json\">fig10_sets.json</a>.</p>\n";
}

DODECA_REGISTER_REPORT_SECTION(20, "Control allocation (Section III)", write_section);

}  // namespace
}  // namespace dodeca::cli
