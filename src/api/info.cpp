#include "dodeca/api/info.hpp"

#include "dodeca/api/json.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/geometry/rotor_directions.hpp"

namespace dodeca::api {

InfoReport info(const Configuration& c) { return {c, summarize(c)}; }

nlohmann::json builtins_json() {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& b : builtin_list()) {
    const Configuration c = builtin(b.name);
    arr.push_back({{"name", b.name}, {"description", b.description}, {"modules", c.size()},
                   {"layers", c.num_layers()}, {"dof", degrees_of_freedom(actuation_matrix(c))}});
  }
  return {{"configurations", arr}};
}

nlohmann::json module_json(const Configuration& c, int i) {
  const auto& m = c.modules()[static_cast<std::size_t>(i)];
  const auto& d = geometry::rotor_directions()[static_cast<std::size_t>(m.rotor)];
  return {{"index", i},
          {"lattice", {m.lattice[0], m.lattice[1], m.lattice[2]}},
          {"layer", c.layer(i)},
          {"position_m", vector3_json(c.position_m(i))},
          {"rotor", vector3_json(d.eta)},
          {"rotor_index", d.index},
          {"tilt_deg", d.tilt_deg},
          {"azimuth_deg", d.azimuth_deg},
          {"spin", m.spin == Spin::kCW ? "cw" : "ccw"}};
}

nlohmann::json to_json(const InfoReport& r) {
  const Configuration& c = r.config;
  const VehicleSummary& s = r.summary;
  nlohmann::json modules = nlohmann::json::array();
  for (int i = 0; i < c.size(); ++i) modules.push_back(module_json(c, i));
  nlohmann::json j = {
      {"name", s.name},
      {"modules", s.modules},
      {"layers", s.layers},
      {"valid", true},
      {"dof", s.dof},
      {"mass_kg", s.mass_kg},
      {"inertia_kgm2", matrix_json(s.inertia_kgm2)},
      {"center_of_mass", vector3_json(s.center_of_mass)},
      {"actuation_matrix", matrix_json(s.actuation_matrix)},
      {"singular_values", vector_json(s.singular_values)},
      {"hover_feasible", s.hover.feasible},
      {"hover", {{"status", to_string(s.hover.status)}, {"message", s.hover.message},
                 {"thrust_to_weight", num(s.hover.thrust_to_weight)}}},
      {"hover_input_pinv", vector_json(s.hover_input_pinv)},
      {"rotor_tilts_deg", vector_json(s.rotor_tilts_deg)},
      {"module_list", modules},
      {"units", {{"length", "m"}, {"force", "N"}, {"torque", "N m"}, {"mass", "kg"}}},
  };
  if (s.hover.feasible) j["hover"]["input"] = vector_json(s.hover.u);
  return j;
}

}  // namespace dodeca::api
