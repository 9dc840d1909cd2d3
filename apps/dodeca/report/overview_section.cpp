// Report section "Configurations" (order 10): a table of the configurations (modules, layers, DOF,
// mass, hover feasibility, thrust-to-weight, pseudo-inverse hover input) and an iso and a top view
// of each (PNG), with the top-view rotor-disc overlaps of fig. 17.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/render/vehicle_render.hpp"

namespace dodeca::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kPictureWidthPx = 900;
constexpr int kQuickPictureWidthPx = 640;

std::string esc(const std::string& s) { return html_escape(s); }

/// A file-name-safe version of a configuration name or path.
std::string file_stem(const std::string& name) {
  std::string s = fs::path(name).stem().string();
  for (char& ch : s) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_') ch = '_';
  }
  return s.empty() ? "config" : s;
}

/// Never prints NaN: non-finite values become a dash.
std::string num(double v, int digits) { return std::isfinite(v) ? fmt(v, digits) : "&ndash;"; }

std::string description_of(const std::string& name) {
  for (const auto& b : builtin_list()) {
    if (b.name == name) return b.description;
  }
  return "configuration file " + name;
}

void write_overview(const ReportContext& ctx, std::ostream& html) {
  struct Row {
    std::string name, stem;
    Configuration config;
    VehicleSummary summary;
    std::vector<render::RotorOverlap> overlaps;
  };
  std::vector<Row> rows;
  for (const std::string& name : ctx.configs) {
    Configuration c = load_config(name);
    VehicleSummary s = summarize(c);
    std::string stem = file_stem(name);
    for (int k = 2; std::any_of(rows.begin(), rows.end(), [&](const Row& r) { return r.stem == stem; }); ++k) {
      stem = file_stem(name) + "_" + std::to_string(k);
    }
    rows.push_back({name, stem, c, std::move(s), {}});
  }
  render::RenderOptions o;
  o.width_px = ctx.quick ? kQuickPictureWidthPx : kPictureWidthPx;
  for (Row& r : rows) {
    for (render::View v : {render::View::kIso, render::View::kTop}) {
      o.view = v;
      const fs::path file = ctx.out_dir / ("overview_" + r.stem + "_" + render::view_name(v) + ".png");
      r.overlaps = render::render_vehicle(r.config, o, file.string()).overlaps;
    }
  }

  html << "<p>The configurations covered by this report. <em>DOF</em> is the rank of the actuation matrix "
          "M<sub>tt</sub> (Definition III.1, SVD with relative threshold 1e-9); <em>hover</em> says whether the "
          "hover wrench t<sup>h</sup> (eq. 10) is reachable with every input in [u<sub>min</sub>, "
          "u<sub>max</sub>] (an LP); <em>T/W</em> is the largest multiple of t<sup>h</sup> so reachable; the "
          "<em>pinv hover input</em> is the range of u<sup>h</sup> = M<sub>tt</sub><sup>+</sup>t<sup>h</sup> over "
          "the modules (Table II reports measured averages of 0.30&ndash;0.58). <em>Overlap</em> counts the "
          "rotor pairs whose discs overlap seen from above (fig. 17).</p>\n";
  html << "<table>\n<tr><th>name</th><th>description</th><th class=\"num\">modules</th><th class=\"num\">layers"
          "</th><th class=\"num\">DOF</th><th class=\"num\">mass (kg)</th><th>hover</th><th class=\"num\">T/W</th>"
          "<th class=\"num\">pinv hover input</th><th class=\"num\">overlap</th><th>pictures</th></tr>\n";
  for (const Row& r : rows) {
    const auto& s = r.summary;
    const double umin = s.hover_input_pinv.size() > 0 ? s.hover_input_pinv.minCoeff() : std::nan("");
    const double umax = s.hover_input_pinv.size() > 0 ? s.hover_input_pinv.maxCoeff() : std::nan("");
    const std::string iso = "overview_" + r.stem + "_iso.png", top = "overview_" + r.stem + "_top.png";
    html << "<tr><td><a href=\"#cfg-" << r.stem << "\"><code>" << esc(r.name) << "</code></a></td><td>"
         << esc(description_of(r.name)) << "</td><td class=\"num\">" << s.modules << "</td><td class=\"num\">"
         << s.layers << "</td><td class=\"num\">" << s.dof << "</td><td class=\"num\">" << num(s.mass_kg, 2)
         << "</td><td class=\"" << (s.hover.feasible ? "yes\">yes" : "no\">no") << "</td><td class=\"num\">"
         << num(s.hover.thrust_to_weight, 2) << "</td><td class=\"num\">" << num(umin, 3) << " &ndash; "
         << num(umax, 3) << "</td><td class=\"num\">" << r.overlaps.size() << "</td><td><a href=\"" << iso
         << "\">iso</a> &middot; <a href=\"" << top << "\">top</a></td></tr>\n";
  }
  html << "</table>\n";
  html << "<p class=\"note\">Pictures: dodecahedron frames (far edges lighter), rotor discs of the 39.3 cm "
          "propellers coloured by spin (CW blue, CCW orange), thrust directions &eta; (green; &#8857; towards the "
          "viewer), module indices; the top view hatches rotor-disc overlap in red. Click a picture for full "
          "size.</p>\n<div class=\"gallery\">\n";
  for (const Row& r : rows) {
    const std::string iso = "overview_" + r.stem + "_iso.png", top = "overview_" + r.stem + "_top.png";
    html << "<figure class=\"card\" id=\"cfg-" << r.stem << "\"><div class=\"pair\"><a href=\"" << iso
         << "\"><img src=\"" << iso << "\" alt=\"" << esc(r.name) << ", iso view\" loading=\"lazy\"></a><a href=\""
         << top << "\"><img src=\"" << top << "\" alt=\"" << esc(r.name) << ", top view\" loading=\"lazy\"></a></div>"
         << "<figcaption><strong><code>" << esc(r.name) << "</code></strong> &mdash; " << r.summary.modules
         << " modules, " << r.summary.layers << " layer" << (r.summary.layers == 1 ? "" : "s") << ", DOF "
         << r.summary.dof;
    if (!r.overlaps.empty()) {
      double worst = 0.0;
      for (const auto& ov : r.overlaps) worst = std::max(worst, ov.fraction);
      html << "; " << r.overlaps.size() << " overlapping rotor pair" << (r.overlaps.size() == 1 ? "" : "s")
           << " (largest covers " << num(100.0 * worst, 0) << "% of a disc)";
    } else {
      html << "; no rotor-disc overlap";
    }
    html << "</figcaption></figure>\n";
  }
  html << "</div>\n";
}

DODECA_REGISTER_REPORT_SECTION(10, "Configurations", write_overview);

}  // namespace
}  // namespace dodeca::cli
