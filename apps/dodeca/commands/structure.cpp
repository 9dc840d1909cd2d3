// `dodeca structure CONFIG`: space-frame analysis of Section IV — σ1 (eq. 28), σ2 (eq. 31), the
// companion indicators, ratios to the quadrotor (Table I), a load case, pictures and exports.

#include <cmath>
#include <iostream>
#include <limits>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/structure/frame_export.hpp"
#include "dodeca/structure/frame_render.hpp"
#include "dodeca/structure/load_cases.hpp"
#include "dodeca/structure/modal.hpp"

namespace dodeca::cli {
namespace {

using namespace dodeca::structure;

struct StructureCliOptions {
  ConfigArgs config;
  bool json = false;
  std::string render;
  std::string vtu;
  std::string frame3dd;
  std::string load_case = "worst";
  std::string backend = "cholmod";
  bool balanced = false;
  bool no_relative = false;
  bool modal = false;
};

/// null for non-finite numbers (never print NaN).
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void setup(CLI::App& app, ExitCode* code) {
  auto opt = std::make_shared<StructureCliOptions>();
  auto* cmd = app.add_subcommand(
      "structure",
      "Structural analysis of the configuration's space frame (Section IV): joints and members "
      "(Definitions IV.1-IV.3), 3-D Euler-Bernoulli beams with the module's tube section, the maximum "
      "compliance sigma1 (eq. 28, m/N) and maximum member axial load sigma2 (eq. 31, N/N) under unit "
      "external forces, their ratios to the quadrotor (Table I), the companion indicators, and a load case "
      "(--load-case worst: sigma2's worst-case forces, fig. 13; sigma1: sigma1's, fig. 12; hover / "
      "full-thrust: physical loads with inertia relief and Euler buckling safety). Frame in metres, "
      "K+ the Moore-Penrose pseudo-inverse computed by a sparse Cholesky factorisation.");
  add_config_args(cmd, opt->config);
  cmd->add_flag("--json", opt->json, "print one JSON object");
  cmd->add_option("--render", opt->render, "draw the deformed frame of the load case (.png or .svg)");
  cmd->add_option("--vtu", opt->vtu, "write the frame with displacements and axial loads as VTK .vtu");
  cmd->add_option("--frame3dd", opt->frame3dd, "write a Frame3DD .3dd input file with the load case");
  cmd->add_option("--load-case", opt->load_case, "worst | sigma1 | hover | full-thrust (default worst)")
      ->check(CLI::IsMember({"worst", "sigma1", "hover", "full-thrust"}));
  cmd->add_option("--backend", opt->backend, "sparse factorisation: cholmod | ldlt (default cholmod)")
      ->check(CLI::IsMember({"cholmod", "ldlt"}));
  cmd->add_flag("--balanced-only", opt->balanced,
                "Deviation from eq. (28)/(31): maximise over balanced force vectors only");
  cmd->add_flag("--no-relative", opt->no_relative, "skip the quadrotor ratios (one analysis less)");
  cmd->add_flag("--modal", opt->modal,
                "also the 6 lowest elastic natural frequencies (consistent mass + lumped module mass) and the "
                "rotor frequency at hover");
  cmd->callback([opt, code] {
    const Configuration c = load_config_args(opt->config);
    StructureOptions so;
    so.balanced_forces_only = opt->balanced;
    so.compliance.backend = opt->backend == "ldlt" ? SparseBackend::kEigenLdlt : SparseBackend::kCholmod;
    auto fa = make_frame_analysis(c, so);
    const StructureResult r = analyze(*fa, so);
    if (r.status == SolveStatus::kInfeasible) throw InfeasibleError(r.message);
    if (r.status != SolveStatus::kOptimal) throw SolverError(r.message);
    double rel1 = std::numeric_limits<double>::quiet_NaN(), rel2 = rel1;
    if (!opt->no_relative) {
      const StructureResult q = analyze_structure(builtin("quadrotor", c.params()), so);
      if (q.status != SolveStatus::kOptimal) throw SolverError("quadrotor reference: " + q.message);
      rel1 = r.sigma1 / q.sigma1;
      rel2 = r.sigma2 / q.sigma2;
    }
    // Load case for pictures / exports.
    FrameFields fields;
    nlohmann::json lc;
    VectorX load;
    const int nj = fa->num_joints();
    if (opt->load_case == "worst" || opt->load_case == "sigma1") {
      const VectorX& f = opt->load_case == "worst" ? r.sigma2_forces : r.sigma1_forces;
      load = fa->forces_to_load(f).col(0);
      const MatrixX v = fa->displacements(load);
      fields.displacement = Eigen::Map<const MatrixX>(fa->translations(v).eval().data(), 3, nj);
      fields.rotation = Eigen::Map<const MatrixX>(fa->rotations(v).eval().data(), 3, nj);
      fields.axial_load = fa->axial_loads(v).col(0);
      fields.force = Eigen::Map<const MatrixX>(f.data(), 3, nj);
      lc = {{"name", opt->load_case},
            {"unit_force_norm", 1.0},
            {"max_displacement_m", fields.displacement.colwise().norm().maxCoeff()},
            {"max_compression_n", std::max(0.0, -fields.axial_load.minCoeff())},
            {"max_tension_n", std::max(0.0, fields.axial_load.maxCoeff())}};
    } else {
      const LoadCaseResult h =
          evaluate_load_case(c, *fa, opt->load_case == "hover" ? LoadCase::kHover : LoadCase::kFullThrust);
      load = h.load;
      fields.displacement = h.displacement;
      fields.axial_load = h.axial_load;
      MatrixX F(3, nj);
      for (int j = 0; j < nj; ++j) F.col(j) = h.load.segment<3>(6 * j);
      fields.force = F;
      lc = {{"name", h.name},
            {"control_input", to_json_vector(h.control_input)},
            {"rigid_acceleration", to_json_vector(h.rigid_acceleration)},
            {"max_displacement_m", h.max_displacement_m},
            {"max_compression_n", h.max_compression_n},
            {"max_tension_n", h.max_tension_n},
            {"most_compressed_member", h.most_compressed_member},
            {"euler_critical_load_n", h.euler_critical_load_n},
            {"min_buckling_safety", num(h.min_buckling_safety)},
            {"critical_member", h.critical_member}};
    }
    if (!opt->render.empty()) {
      FrameRenderOptions ro;
      ro.title = c.name() + ": " + opt->load_case + " load case (red compression, blue tension)";
      render_frame(opt->render, fa->frame(), fields, ro);
    }
    if (!opt->vtu.empty()) write_vtu(opt->vtu, fa->frame(), fields);
    if (!opt->frame3dd.empty())
      write_frame3dd(opt->frame3dd, fa->frame(), fa->section(), fa->solver().project(load).col(0),
                     fa->solver().pinned_joint(), c.name() + " " + opt->load_case);
    nlohmann::json modal;
    if (opt->modal) {
      const ModalResult m = modal_analysis(c, *fa);
      if (m.status != SolveStatus::kOptimal) throw SolverError(m.message);
      modal = {{"frequencies_hz", to_json_vector(m.frequencies_hz)},
               {"hover_rotor_hz", m.hover_rotor_hz},
               {"total_mass_kg", m.total_mass_kg}};
    }
    const auto& wm = fa->frame().members[static_cast<std::size_t>(r.worst_member)];
    const nlohmann::json worst = {{"index", r.worst_member},
                                  {"module", fa->frame().member_module[static_cast<std::size_t>(r.worst_member)]},
                                  {"joints", {wm[0], wm[1]}},
                                  {"axial_load_per_unit_force", -r.sigma2}};
    const double secs = r.seconds_sigma1 + r.seconds_sigma2 + r.seconds_companions;
    if (opt->json) {
      nlohmann::json j = {
          {"name", c.name()},
          {"modules", c.size()},
          {"joints", r.joints},
          {"members", r.members},
          {"sigma1", r.sigma1},
          {"sigma2", r.sigma2},
          {"sigma1_rel_quadrotor", num(rel1)},
          {"sigma2_rel_quadrotor", num(rel2)},
          {"worst_member", worst},
          {"companions",
           {{"forces_to_rotations", r.forces_to_rotations},
            {"moments_to_translations", r.moments_to_translations},
            {"moments_to_rotations", r.moments_to_rotations}}},
          {"sigma2_method", r.sigma2_method},
          {"sigma2_certified", r.sigma2_certified},
          {"balanced_forces_only", opt->balanced},
          {"units",
           {{"length", "m"},
            {"sigma1", "m/N"},
            {"sigma2", "N/N"},
            {"forces_to_rotations", "rad/N"},
            {"moments_to_translations", "m/(N m)"},
            {"moments_to_rotations", "rad/(N m)"},
            {"length_unit_m", r.length_unit_m}}},
          {"section",
           {{"area_m2", fa->section().area_m2},
            {"moment_m4", fa->section().moment_y_m4},
            {"torsion_m4", fa->section().torsion_m4},
            {"youngs_modulus_pa", fa->section().youngs_modulus_pa},
            {"shear_modulus_pa", fa->section().shear_modulus_pa}}},
          {"load_case", lc},
          {"solver",
           {{"name", std::string(to_string(so.compliance.backend)) + " + spectra-lanczos"},
            {"status", to_string(r.status)},
            {"seconds", secs},
            {"factor_nonzeros", r.factor_nonzeros},
            {"rcond", r.rcond},
            {"pinned_joint", r.pinned_joint},
            {"lanczos_operations", r.lanczos_operations},
            {"members_solved", r.sigma2_members_solved}}},
      };
      if (opt->modal) j["modal"] = modal;
      print_json(j);
    } else {
      std::cout << c.name() << ": frame of " << r.joints << " joints, " << r.members << " members (tube "
                << fmt(c.params().tube.outer_diameter_m * 1e3, 1) << " x " << fmt(c.params().tube.wall_m * 1e3, 1)
                << " mm, metres)\n\n";
      Table t({"indicator", "value", "unit", "rel. quadrotor"});
      auto rel = [](double v) { return std::isfinite(v) ? fmt(v, 3) : std::string("-"); };
      t.add_row({"sigma1 (eq. 28)", fmt(r.sigma1 * 1e3, 6) + "e-3", "m/N", rel(rel1)});
      t.add_row({"sigma2 (eq. 31)", fmt(r.sigma2, 4), "N/N", rel(rel2)});
      t.add_row({"forces -> rotations", fmt(r.forces_to_rotations * 1e3, 4) + "e-3", "rad/N", ""});
      t.add_row({"moments -> translations", fmt(r.moments_to_translations * 1e3, 4) + "e-3", "m/(N m)", ""});
      t.add_row({"moments -> rotations", fmt(r.moments_to_rotations * 1e3, 4) + "e-3", "rad/(N m)", ""});
      std::cout << t.str() << "\nworst member " << r.worst_member << " (module " << worst["module"].get<int>()
                << ", joints " << wm[0] << "-" << wm[1] << "), sigma2 " << r.sigma2_method
                << (r.sigma2_certified ? "" : " (not certified)") << "\n";
      std::cout << "load case " << opt->load_case << ": max displacement "
                << fmt(lc["max_displacement_m"].get<double>() * 1e6, 3) << " um, max compression "
                << fmt(lc["max_compression_n"].get<double>(), 4) << " N, max tension "
                << fmt(lc["max_tension_n"].get<double>(), 4) << " N";
      if (lc.contains("min_buckling_safety"))
        std::cout << ", min buckling safety "
                  << (lc["min_buckling_safety"].is_null() ? std::string("-") : fmt(lc["min_buckling_safety"].get<double>(), 1));
      if (opt->modal) {
        std::cout << "\nlowest natural frequencies (Hz):";
        for (const auto& f : modal["frequencies_hz"]) std::cout << " " << fmt(f.get<double>(), 1);
        std::cout << "; rotor at hover " << fmt(modal["hover_rotor_hz"].get<double>(), 1) << " Hz (estimate)";
      }
      std::cout << "\n" << fmt(secs, 3) << " s (" << to_string(so.compliance.backend) << ", " << r.lanczos_operations
                << " Lanczos products, " << r.sigma2_members_solved << " member solves)\n";
    }
    *code = ExitCode::kOk;
  });
}

DODECA_REGISTER_COMMAND("structure", setup);

}  // namespace
}  // namespace dodeca::cli
