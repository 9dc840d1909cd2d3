// `dodeca structure CONFIG`: space-frame analysis of Section IV — σ1 (eq. 28), σ2 (eq. 31), the
// companion indicators, ratios to the quadrotor (Table I), a load case, pictures and exports.

#include <cmath>
#include <iostream>
#include <limits>

#include "cli_common.hpp"
#include "schema_options.hpp"
#include "command_registry.hpp"
#include "dodeca/api/structure.hpp"

namespace dodeca::cli {
namespace {

using namespace dodeca::structure;

struct StructureCliOptions {
  ConfigArgs config;
  bool json = false;
  std::string render;
  std::string vtu;
  std::string frame3dd;
  SchemaOptions<api::StructureRequest> options;  ///< every computation option (api::structure_schema)
};

void print_human(const Configuration& c, const api::StructureReport& rep) {
  const StructureResult& r = rep.result;
  const FrameAnalysis& fa = *rep.analysis;
  const nlohmann::json& lc = rep.load_case.json;
  const auto& wm = fa.frame().members[static_cast<std::size_t>(r.worst_member)];
  std::cout << c.name() << ": frame of " << r.joints << " joints, " << r.members << " members (tube "
            << fmt(c.params().tube.outer_diameter_m * 1e3, 1) << " x " << fmt(c.params().tube.wall_m * 1e3, 1)
            << " mm, metres)\n\n";
  Table t({"indicator", "value", "unit", "rel. quadrotor"});
  auto rel = [](double v) { return std::isfinite(v) ? fmt(v, 3) : std::string("-"); };
  t.add_row({"sigma1 (eq. 28)", fmt(r.sigma1 * 1e3, 6) + "e-3", "m/N", rel(rep.sigma1_rel_quadrotor)});
  t.add_row({"sigma2 (eq. 31)", fmt(r.sigma2, 4), "N/N", rel(rep.sigma2_rel_quadrotor)});
  t.add_row({"forces -> rotations", fmt(r.forces_to_rotations * 1e3, 4) + "e-3", "rad/N", ""});
  t.add_row({"moments -> translations", fmt(r.moments_to_translations * 1e3, 4) + "e-3", "m/(N m)", ""});
  t.add_row({"moments -> rotations", fmt(r.moments_to_rotations * 1e3, 4) + "e-3", "rad/(N m)", ""});
  std::cout << t.str() << "\nworst member " << r.worst_member << " (module "
            << fa.frame().member_module[static_cast<std::size_t>(r.worst_member)] << ", joints " << wm[0] << "-"
            << wm[1] << "), sigma2 " << r.sigma2_method << (r.sigma2_certified ? "" : " (not certified)") << "\n";
  std::cout << "load case " << rep.request.load_case << ": max displacement "
            << fmt(lc["max_displacement_m"].get<double>() * 1e6, 3) << " um, max compression "
            << fmt(lc["max_compression_n"].get<double>(), 4) << " N, max tension "
            << fmt(lc["max_tension_n"].get<double>(), 4) << " N";
  if (lc.contains("min_buckling_safety"))
    std::cout << ", min buckling safety "
              << (lc["min_buckling_safety"].is_null() ? std::string("-") : fmt(lc["min_buckling_safety"].get<double>(), 1));
  if (rep.modal) {
    std::cout << "\nlowest natural frequencies (Hz):";
    for (Eigen::Index k = 0; k < rep.modal->frequencies_hz.size(); ++k)
      std::cout << " " << fmt(rep.modal->frequencies_hz[k], 1);
    std::cout << "; rotor at hover " << fmt(rep.modal->hover_rotor_hz, 1) << " Hz (estimate)";
  }
  std::cout << "\n" << fmt(r.seconds_sigma1 + r.seconds_sigma2 + r.seconds_companions, 3) << " s ("
            << to_string(rep.backend) << ", " << r.lanczos_operations << " Lanczos products, " << r.sigma2_members_solved
            << " member solves)\n";
}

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
  opt->options.add(cmd, api::structure_schema());
  cmd->callback([opt, code] {
    api::refuse_input_as_output(opt->config, "--render", opt->render);
    api::refuse_input_as_output(opt->config, "--vtu", opt->vtu);
    api::refuse_input_as_output(opt->config, "--frame3dd", opt->frame3dd);
    const Configuration c = load_config_args(opt->config);
    api::StructureRequest q;
    opt->options.apply(q);
    q.progress = stderr_progress("structure: sigma2", "members");
    q.cancel = interrupt_token();
    const api::StructureReport rep = api::structure(c, q);
    if (rep.result.status == SolveStatus::kInterrupted) {
      // What there is: sigma1 and sigma2 over the members solved; no files (they need the load case).
      if (opt->json)
        print_json(api::to_json(rep));
      else
        std::cout << c.name() << ": sigma1 " << fmt(rep.result.sigma1 * 1e3, 6) << "e-3 m/N, sigma2 >= "
                  << fmt(rep.result.sigma2, 4) << " N/N (" << rep.result.sigma2_members_solved << " of "
                  << rep.result.members << " members solved)\n";
      std::cerr << "dodeca structure: interrupted; the output is partial (" << rep.result.message << ")\n";
      *code = ExitCode::kInterrupted;
      return;
    }
    api::write_structure_files(rep, opt->render, opt->vtu, opt->frame3dd);
    if (opt->json)
      print_json(api::to_json(rep));
    else
      print_human(c, rep);
    *code = ExitCode::kOk;
  });
}

DODECA_REGISTER_COMMAND("structure", setup);

}  // namespace
}  // namespace dodeca::cli
