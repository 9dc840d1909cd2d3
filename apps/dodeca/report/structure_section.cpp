// Report section "Structure" (order 40): Table I beside the paper's values, figs. 12–13 for the
// quadrotor (deformed shapes under the worst-case forces of σ1 and σ2), and the hover / full-thrust
// load cases with Euler buckling safety (beyond the paper).

#include <cmath>
#include <map>
#include <ostream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/api/structure.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/render/frame_render.hpp"
#include "dodeca/structure/load_cases.hpp"
#include "dodeca/structure/modal.hpp"

namespace dodeca::cli {
namespace {

using namespace dodeca::structure;

constexpr int kFigureWidthPx = 760;
constexpr int kFigureHeightPx = 560;

/// Table I of the paper: name, modules, layers, σ1 and σ2 relative to the quadrotor.
struct PaperRow {
  const char* config;
  const char* paper_name;
  double sigma1, sigma2;
};
constexpr PaperRow kTableI[] = {{"quadrotor", "Quadrotor", 1.0, 1.0},
                                {"tetra-quad", "Tetrahedron Quadrotor", 0.265, 0.764},
                                {"array-4x4", "16-module Array", 8.741, 1.361},
                                {"tetra-hexadeca", "Tetrahedron Hexadecarotor", 1.391, 1.071},
                                {"hexarotor", "Hexarotor", 1.825, 1.097},
                                {"tetra-deca", "Tetrahedron Decarotor", 0.544, 0.831}};

std::string num(double v, int digits) { return std::isfinite(v) ? fmt(v, digits) : "&ndash;"; }

void write_structure(const ReportContext& ctx, std::ostream& html) {
  html << "<p>Space-frame analysis of Section IV: every module edge is a 3-D Euler&ndash;Bernoulli beam "
          "(tube 10&nbsp;mm &times; 1&nbsp;mm, E = 70&nbsp;GPa, G = 13.5&nbsp;GPa, J = 2I), the frame in metres, "
          "K<sup>+</sup> the Moore&ndash;Penrose pseudo-inverse applied by a sparse Cholesky factorisation with "
          "the rigid-body modes projected out (eqs. 21&ndash;23). &sigma;<sub>1</sub> (eq. 28) is the largest "
          "eigenvalue of M<sup>tr</sup>K<sup>+</sup>M<sup>tr&#8868;</sup> (Lanczos), &sigma;<sub>2</sub> (eq. 31) the "
          "largest member axial load under unit-norm external forces.</p>\n";
  // Table I.
  const Configuration quad = builtin("quadrotor");
  const StructureResult q = analyze_structure(quad);
  if (q.status != SolveStatus::kOptimal) throw SolverError("structure: quadrotor: " + q.message);
  html << "<table>\n<tr><th>configuration</th><th>modules</th><th>layers</th><th>joints</th><th>members</th>"
          "<th>&sigma;<sub>1</sub> (m/N)</th><th>&sigma;<sub>2</sub> (N/N)</th><th>&sigma;<sub>1</sub> rel.</th>"
          "<th>paper</th><th>&sigma;<sub>2</sub> rel.</th><th>paper</th><th>max |&Delta;|</th></tr>\n";
  double worst_dev = 0.0;
  for (const auto& row : kTableI) {
    const Configuration c = builtin(row.config);
    const StructureResult r = analyze_structure(c);
    if (r.status != SolveStatus::kOptimal) throw SolverError(std::string("structure: ") + row.config + ": " + r.message);
    const double r1 = r.sigma1 / q.sigma1, r2 = r.sigma2 / q.sigma2;
    const double dev = std::max(std::abs(r1 - row.sigma1), std::abs(r2 - row.sigma2));
    worst_dev = std::max(worst_dev, dev);
    html << "<tr><td>" << row.paper_name << " (<code>" << row.config << "</code>)</td><td>" << c.size() << "</td><td>"
         << c.num_layers() << "</td><td>" << r.joints << "</td><td>" << r.members << "</td><td>"
         << num(r.sigma1 * 1e3, 4) << "e-3</td><td>" << num(r.sigma2, 3) << "</td><td>" << num(r1, 3) << "</td><td>"
         << num(row.sigma1, 3) << "</td><td>" << num(r2, 3) << "</td><td>" << num(row.sigma2, 3) << "</td><td>"
         << num(dev, 3) << "</td></tr>\n";
  }
  html << "</table>\n<p>Table I reproduced: largest deviation from the paper's ratios " << num(worst_dev, 4)
       << ". The ratios depend on the length unit (K<sup>+</sup> mixes metres and radians): in inradius units "
          "tetra-hexadeca's &sigma;<sub>1</sub> ratio would be 1.30 instead of 1.39 (docs/structure.md).</p>\n";

  // Figures 12 and 13 for the quadrotor.
  auto fa = make_frame_analysis(quad);
  const StructureResult r = analyze(*fa);
  dodeca::render::FrameRenderOptions ro;
  ro.width_px = kFigureWidthPx;
  ro.height_px = kFigureHeightPx;
  ro.title = "fig. 12: quadrotor under the sigma1 worst-case unit forces";
  dodeca::render::render_frame((ctx.out_dir / "structure_fig12_quadrotor.png").string(), fa->frame(), api::fields_for_forces(*fa, r.sigma1_forces), ro);
  ro.title = "fig. 13: quadrotor under the sigma2 worst-case unit forces";
  dodeca::render::render_frame((ctx.out_dir / "structure_fig13_quadrotor.png").string(), fa->frame(), api::fields_for_forces(*fa, r.sigma2_forces), ro);
  html << "<figure><img src=\"structure_fig12_quadrotor.png\" alt=\"fig. 12\"><figcaption>Fig. 12: deformed quadrotor "
          "under the unit force vector maximising the translational displacement (eq. 28), unloaded frame in grey, "
          "forces as green arrows; displacements exaggerated.</figcaption></figure>\n"
       << "<figure><img src=\"structure_fig13_quadrotor.png\" alt=\"fig. 13\"><figcaption>Fig. 13: deformed quadrotor "
          "under the unit force vector yielding the worst axial load (eq. 31, member "
       << r.worst_member << " in compression, " << num(r.sigma2, 3)
       << " N per N). Red: compression, blue: tension, intensity &prop; |load|.</figcaption></figure>\n";

  // Beyond the paper: load cases.
  html << "<h3>Hover and full-thrust load cases (beyond the paper)</h3>\n<table>\n<tr><th>configuration</th><th>case</th>"
          "<th>max displacement (&micro;m)</th><th>max compression (N)</th><th>max tension (N)</th>"
          "<th>Euler P<sub>cr</sub> (N)</th><th>min buckling safety</th></tr>\n";
  for (const auto& row : kTableI) {
    if (ctx.quick && std::string(row.config) != "quadrotor" && std::string(row.config) != "tetra-quad") continue;
    const Configuration c = builtin(row.config);
    auto fc = make_frame_analysis(c);
    for (LoadCase lc : {LoadCase::kHover, LoadCase::kFullThrust}) {
      const LoadCaseResult h = evaluate_load_case(c, *fc, lc);
      html << "<tr><td><code>" << row.config << "</code></td><td>" << h.name << "</td><td>"
           << num(h.max_displacement_m * 1e6, 2) << "</td><td>" << num(h.max_compression_n, 2) << "</td><td>"
           << num(h.max_tension_n, 2) << "</td><td>" << num(h.euler_critical_load_n, 1) << "</td><td>"
           << num(h.min_buckling_safety, 1) << "</td></tr>\n";
    }
  }
  html << "</table>\n<p>Module thrust, drag torque and weight are shared by the module's 20 vertex joints; inertia "
          "relief balances the full-thrust case. Safety factors use pinned&ndash;pinned Euler buckling (conservative "
          "for rigid joints).</p>\n";

  // Beyond the paper: modal analysis.
  html << "<h3>Lowest natural frequencies (beyond the paper)</h3>\n<table>\n<tr><th>configuration</th>"
          "<th>elastic modes 1&ndash;6 (Hz)</th><th>rotor at hover (Hz, estimate)</th></tr>\n";
  for (const char* name : {"quadrotor", "tetra-quad", "hexarotor"}) {
    const Configuration c = builtin(name);
    auto fc = make_frame_analysis(c);
    const ModalResult m = modal_analysis(c, *fc);
    if (m.status != SolveStatus::kOptimal) throw SolverError(std::string("modal: ") + name + ": " + m.message);
    html << "<tr><td><code>" << name << "</code></td><td>";
    for (Eigen::Index k = 0; k < m.frequencies_hz.size(); ++k) html << (k ? ", " : "") << num(m.frequencies_hz[k], 1);
    html << "</td><td>" << num(m.hover_rotor_hz, 1) << "</td></tr>\n";
  }
  html << "</table>\n<p>Consistent beam mass (carbon tube, 1600 kg/m<sup>3</sup>) plus each module's remaining "
          "mass lumped at its 20 vertices; shift-invert Lanczos (Spectra). The rotor frequency uses an estimated "
          "138 rev/s at u = 1 (C<sub>T</sub> &asymp; 0.1, docs/structure.md).</p>\n";
}

DODECA_REGISTER_REPORT_SECTION(40, "Structure (Section IV)", write_structure);

}  // namespace
}  // namespace dodeca::cli
