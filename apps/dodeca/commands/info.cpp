// `dodeca info CONFIG`: validity, DOF, mass, inertia, actuation matrix, hover feasibility (docs/cli.md).

#include <iostream>

#include "cli_common.hpp"
#include "command_registry.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace dodeca::cli {
namespace {

struct InfoOptions {
  ConfigArgs config;
  bool json = false;
  bool show_config = false;
};

nlohmann::json info_json(const Configuration& c, const VehicleSummary& s) {
  nlohmann::json modules = nlohmann::json::array();
  for (int i = 0; i < c.size(); ++i) {
    const auto& m = c.modules()[static_cast<std::size_t>(i)];
    const auto& d = geometry::rotor_directions()[static_cast<std::size_t>(m.rotor)];
    const Vector3 p = c.position_m(i);
    modules.push_back({{"index", i},
                       {"lattice", {m.lattice[0], m.lattice[1], m.lattice[2]}},
                       {"layer", c.layer(i)},
                       {"position_m", {p.x(), p.y(), p.z()}},
                       {"rotor", {d.eta.x(), d.eta.y(), d.eta.z()}},
                       {"rotor_index", d.index},
                       {"tilt_deg", d.tilt_deg},
                       {"azimuth_deg", d.azimuth_deg},
                       {"spin", m.spin == Spin::kCW ? "cw" : "ccw"}});
  }
  nlohmann::json j = {
      {"name", s.name},
      {"modules", s.modules},
      {"layers", s.layers},
      {"valid", true},
      {"dof", s.dof},
      {"mass_kg", s.mass_kg},
      {"inertia_kgm2", to_json(s.inertia_kgm2)},
      {"center_of_mass", {s.center_of_mass.x(), s.center_of_mass.y(), s.center_of_mass.z()}},
      {"actuation_matrix", to_json(s.actuation_matrix)},
      {"singular_values", to_json_vector(s.singular_values)},
      {"hover_feasible", s.hover.feasible},
      {"hover", {{"status", to_string(s.hover.status)}, {"message", s.hover.message},
                 {"thrust_to_weight", s.hover.thrust_to_weight}}},
      {"hover_input_pinv", to_json_vector(s.hover_input_pinv)},
      {"rotor_tilts_deg", to_json_vector(s.rotor_tilts_deg)},
      {"module_list", modules},
      {"units", {{"length", "m"}, {"force", "N"}, {"torque", "N m"}, {"mass", "kg"}}},
  };
  if (s.hover.feasible) j["hover"]["input"] = to_json_vector(s.hover.u);
  return j;
}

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
    const VehicleSummary s = summarize(c);
    if (opt->json)
      print_json(info_json(c, s));
    else
      print_human(c, s);
    *code = ExitCode::kOk;
  });
}

DODECA_REGISTER_COMMAND("info", setup);

}  // namespace
}  // namespace dodeca::cli
