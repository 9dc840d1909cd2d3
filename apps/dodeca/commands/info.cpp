// `dodeca info CONFIG`: validity, DOF, mass, inertia, actuation matrix, hover feasibility (docs/cli.md).

#include <iostream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/api/info.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace dodeca::cli {
namespace {

struct InfoOptions {
  ConfigArgs config;
  bool json = false;
  bool show_config = false;
};

void print_human(const Configuration& c, const VehicleSummary& s) {
  std::cout << s.name << ": " << s.modules << " modules, " << s.layers << " layer(s), " << s.dof << "DOF, valid\n"
            << "mass " << fmt(s.mass_kg, 3) << " kg, thrust-to-weight " << fmt(s.hover.thrust_to_weight, 3)
            << ", hover " << (s.hover.feasible ? "feasible" : "NOT feasible: " + s.hover.message) << "\n\n";
  Table t({"#", "lattice", "layer", "x (m)", "y (m)", "z (m)", "tilt", "azimuth", "spin", "u_h (pinv)"});
  for (int i = 0; i < c.size(); ++i) {
    const auto& m = c.modules()[static_cast<std::size_t>(i)];
    const auto& d = geometry::rotor_directions()[static_cast<std::size_t>(m.rotor)];
    const Vector3 p = c.position_m(i);
    t.add_row({std::to_string(i),
               "[" + std::to_string(m.lattice[0]) + "," + std::to_string(m.lattice[1]) + "," +
                   std::to_string(m.lattice[2]) + "]",
               std::to_string(c.layer(i)), fmt(p.x()), fmt(p.y()), fmt(p.z()), fmt(d.tilt_deg, 2),
               fmt(d.azimuth_deg, 2), m.spin == Spin::kCW ? "cw" : "ccw", fmt(s.hover_input_pinv(i), 3)});
  }
  std::cout << t.str() << "\ninertia (kg m^2):\n";
  for (int r = 0; r < 3; ++r)
    std::cout << "  " << fmt(s.inertia_kgm2(r, 0), 4) << "  " << fmt(s.inertia_kgm2(r, 1), 4) << "  "
              << fmt(s.inertia_kgm2(r, 2), 4) << "\n";
  std::cout << "singular values of M_tt:";
  for (Eigen::Index i = 0; i < s.singular_values.size(); ++i) std::cout << " " << fmt(s.singular_values(i), 4);
  std::cout << "\n";
}

void setup(CLI::App& app, ExitCode* code) {
  auto opt = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand("info",
                                 "Validate a configuration and report its vehicle model: layers, DOF (rank of the "
                                 "actuation matrix M_tt, Definition III.1), mass and inertia (eqs. 3-4), M_tt "
                                 "(Fact II.6), hover feasibility (LP) and thrust-to-weight margin");
  add_config_args(cmd, opt->config);
  cmd->add_flag("--json", opt->json, "print one JSON object");
  cmd->add_flag("--config", opt->show_config, "print the configuration in file format (after --set overrides)");
  cmd->callback([opt, code] {
    const Configuration c = load_config_args(opt->config);
    if (opt->show_config) {
      print_json(config_to_json(c));
      *code = ExitCode::kOk;
      return;
    }
    const api::InfoReport r = api::info(c);
    if (opt->json)
      print_json(api::to_json(r));
    else
      print_human(c, r.summary);
    *code = ExitCode::kOk;
  });
}

DODECA_REGISTER_COMMAND("info", setup);

}  // namespace
}  // namespace dodeca::cli
