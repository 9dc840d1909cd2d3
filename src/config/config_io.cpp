#include "dodeca/config/config_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "dodeca/atomic_file.hpp"
#include "dodeca/config/builtins.hpp"
#include "dodeca/config/json_text.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/status.hpp"

namespace dodeca {
namespace {

using nlohmann::json;

std::string type_name(const json& j) { return j.type_name(); }

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw InputError(path + ": " + what); }

void require_object(const json& j, const std::string& path) {
  if (!j.is_object()) fail(path, "expected an object, got " + type_name(j));
}

void reject_unknown_keys(const json& j, const std::string& path, const std::set<std::string>& allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!allowed.count(it.key())) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(path + "." + it.key(), "unknown key (allowed: " + list + ")");
    }
  }
}

double get_number(const json& j, const std::string& path) {
  if (!j.is_number()) fail(path, "expected a number, got " + type_name(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "must be finite");
  return v;
}

int get_int(const json& j, const std::string& path) {
  if (!j.is_number_integer()) {
    if (j.is_number_float()) {
      const double v = j.get<double>();
      if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e9) return static_cast<int>(v);
      if (std::isfinite(v) && v == std::floor(v))
        fail(path, "integer out of range: " + j.dump() + " (allowed -1000000000 to 1000000000)");
    }
    fail(path, "expected an integer, got " + (j.is_number() ? j.dump() : type_name(j)));
  }
  const auto v = j.get<long long>();
  if (j.is_number_unsigned() && j.get<unsigned long long>() > 1000000000ULL)
    fail(path, "integer out of range: " + j.dump() + " (allowed -1000000000 to 1000000000)");
  if (v > 1000000000LL || v < -1000000000LL)
    fail(path, "integer out of range: " + j.dump() + " (allowed -1000000000 to 1000000000)");
  return static_cast<int>(v);
}

std::string get_string(const json& j, const std::string& path) {
  if (!j.is_string()) fail(path, "expected a string, got " + type_name(j));
  return j.get<std::string>();
}

Vector3 get_vector3(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) fail(path, "expected an array of 3 numbers");
  return {get_number(j[0], path + "[0]"), get_number(j[1], path + "[1]"), get_number(j[2], path + "[2]")};
}

std::string describe_direction(int k) {
  const auto& d = geometry::rotor_directions()[static_cast<std::size_t>(k)];
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << "#" << k << " (tilt " << d.tilt_deg << " deg, azimuth " << d.azimuth_deg << " deg)";
  return s.str();
}

int parse_rotor(const json& j, const std::string& path, double tol_deg) {
  Vector3 v;
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "up") return geometry::up_direction();
    if (s == "down") return geometry::down_direction();
    fail(path, "unknown rotor name '" + s + "' (use \"up\", \"down\", [x, y, z] or {\"tilt_deg\", \"azimuth_deg\"})");
  } else if (j.is_array()) {
    v = get_vector3(j, path);
    if (v.norm() == 0.0) fail(path, "direction vector must be non-zero");
  } else if (j.is_object()) {
    reject_unknown_keys(j, path, {"tilt_deg", "azimuth_deg"});
    if (!j.contains("tilt_deg")) fail(path + ".tilt_deg", "missing field");
    const double tilt = get_number(j["tilt_deg"], path + ".tilt_deg");
    const double az = j.contains("azimuth_deg") ? get_number(j["azimuth_deg"], path + ".azimuth_deg") : 0.0;
    v = geometry::direction_from_tilt_azimuth(tilt, az);
  } else {
    fail(path, "expected \"up\", \"down\", a direction [x, y, z] or {\"tilt_deg\", \"azimuth_deg\"}, got " +
                   type_name(j));
  }
  double angle = 0.0;
  const int k = geometry::nearest_direction(v, &angle);
  if (angle > tol_deg) {
    // Name the nearest feasible directions so the designer can pick one.
    std::vector<std::pair<double, int>> by_angle;
    const Vector3 u = v.normalized();
    for (const auto& d : geometry::rotor_directions())
      by_angle.push_back({std::acos(std::clamp(u.dot(d.eta), -1.0, 1.0)) * 180.0 / M_PI, d.index});
    std::sort(by_angle.begin(), by_angle.end());
    std::ostringstream s;
    s.precision(2);
    s << std::fixed << "direction is " << angle << " deg from the nearest feasible rotor direction (tolerance "
      << tol_deg << " deg); nearest: ";
    for (int i = 0; i < 3; ++i) s << (i ? ", " : "") << describe_direction(by_angle[static_cast<std::size_t>(i)].second);
    fail(path, s.str());
  }
  return k;
}

Spin parse_spin(const json& j, const std::string& path) {
  if (j.is_string()) {
    std::string s = j.get<std::string>();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (s == "cw") return Spin::kCW;
    if (s == "ccw") return Spin::kCCW;
    fail(path, "unknown spin '" + j.get<std::string>() + "' (use \"cw\" or \"ccw\")");
  }
  if (j.is_number_integer()) {
    const auto v = j.get<long long>();
    if (v == 1) return Spin::kCW;
    if (v == -1) return Spin::kCCW;
  }
  fail(path, "expected \"cw\" or \"ccw\" (or +1 / -1), got " + j.dump());
}

}  // namespace

ModuleParams module_params_from_json(const json& j, const std::string& path) {
  require_object(j, path);
  reject_unknown_keys(j, path,
                      {"preset", "mass_kg", "inertia_kgm2", "inradius_m", "thrust_coefficient_n",
                       "torque_coefficient_nm", "u_min", "u_max", "tube"});
  ModuleParams p = module_preset("prototype");
  if (j.contains("preset")) {
    const std::string preset = get_string(j["preset"], path + ".preset");
    try {
      p = module_preset(preset);
    } catch (const InputError&) {
      fail(path + ".preset", "unknown preset '" + preset + "' (known: prototype)");
    }
  }
  auto num = [&](const char* key, double& field) {
    if (j.contains(key)) field = get_number(j[key], path + "." + key);
  };
  num("mass_kg", p.mass_kg);
  num("inradius_m", p.inradius_m);
  num("thrust_coefficient_n", p.thrust_coefficient_n);
  num("torque_coefficient_nm", p.torque_coefficient_nm);
  num("u_min", p.u_min);
  num("u_max", p.u_max);
  if (j.contains("inertia_kgm2")) {
    const json& J = j["inertia_kgm2"];
    const std::string ip = path + ".inertia_kgm2";
    if (J.is_number()) {
      p.inertia_kgm2 = Matrix3::Identity() * get_number(J, ip);
    } else if (J.is_array() && J.size() == 3 && J[0].is_number()) {
      p.inertia_kgm2 = get_vector3(J, ip).asDiagonal();
    } else if (J.is_array() && J.size() == 3) {
      for (int r = 0; r < 3; ++r) p.inertia_kgm2.row(r) = get_vector3(J[static_cast<std::size_t>(r)], ip + "[" + std::to_string(r) + "]");
    } else {
      fail(ip, "expected a 3x3 array of numbers (or a diagonal [Ixx, Iyy, Izz], or one number)");
    }
  }
  if (j.contains("tube")) {
    const json& t = j["tube"];
    const std::string tp = path + ".tube";
    require_object(t, tp);
    reject_unknown_keys(t, tp, {"outer_diameter_m", "wall_m", "youngs_modulus_pa", "shear_modulus_pa"});
    auto tnum = [&](const char* key, double& field) {
      if (t.contains(key)) field = get_number(t[key], tp + "." + key);
    };
    tnum("outer_diameter_m", p.tube.outer_diameter_m);
    tnum("wall_m", p.tube.wall_m);
    tnum("youngs_modulus_pa", p.tube.youngs_modulus_pa);
    tnum("shear_modulus_pa", p.tube.shear_modulus_pa);
  }
  if (auto e = p.validate(); !e.empty()) {
    // validate() names fields as module.<field>; re-anchor at `path`.
    if (e.rfind("module", 0) == 0) e = path + e.substr(6);
    throw InputError(e);
  }
  return p;
}

Configuration config_from_json(const json& j, double rotor_tol_deg) {
  require_object(j, "configuration");
  reject_unknown_keys(j, "configuration", {"format", "version", "name", "description", "module", "modules"});
  if (!j.contains("format")) fail("format", "missing field (expected \"dodeca-config\")");
  if (get_string(j["format"], "format") != kConfigFormat)
    fail("format", "expected \"dodeca-config\", got \"" + j["format"].get<std::string>() + "\"");
  if (!j.contains("version")) fail("version", "missing field (expected 1)");
  const int version = get_int(j["version"], "version");
  if (version != kConfigVersion)
    fail("version", "unsupported version " + std::to_string(version) + " (this dodeca reads version 1)");
  const std::string name = j.contains("name") ? get_string(j["name"], "name") : "unnamed";
  ModuleParams params = j.contains("module") ? module_params_from_json(j["module"], "module") : module_preset("prototype");
  if (!j.contains("modules")) fail("modules", "missing field");
  const json& mods = j["modules"];
  if (!mods.is_array()) fail("modules", "expected an array, got " + type_name(mods));
  if (mods.empty()) fail("modules", "the configuration has no modules");
  std::vector<ModuleSpec> specs;
  for (std::size_t i = 0; i < mods.size(); ++i)
    specs.push_back(module_spec_from_json(mods[i], "modules[" + std::to_string(i) + "]", rotor_tol_deg));
  return Configuration::create(name, std::move(specs), std::move(params));
}

ModuleSpec module_spec_from_json(const json& m, const std::string& path, double rotor_tol_deg) {
  require_object(m, path);
  reject_unknown_keys(m, path, {"lattice", "rotor", "spin"});
  for (const char* key : {"lattice", "rotor", "spin"})
    if (!m.contains(key)) fail(path + "." + key, "missing field");
  const json& l = m["lattice"];
  if (!l.is_array() || l.size() != 3) fail(path + ".lattice", "expected an array of 3 integers");
  ModuleSpec s;
  for (std::size_t k = 0; k < 3; ++k) s.lattice[k] = get_int(l[k], path + ".lattice[" + std::to_string(k) + "]");
  s.rotor = parse_rotor(m["rotor"], path + ".rotor", rotor_tol_deg);
  s.spin = parse_spin(m["spin"], path + ".spin");
  return s;
}

Configuration config_from_text(const std::string& text, double rotor_tol_deg) {
  return config_from_json(parse_json_strict(text), rotor_tol_deg);
}

json module_params_to_json(const ModuleParams& p) {
  json J = json::array();
  for (int r = 0; r < 3; ++r) J.push_back({p.inertia_kgm2(r, 0), p.inertia_kgm2(r, 1), p.inertia_kgm2(r, 2)});
  return {{"preset", p.preset},
          {"mass_kg", p.mass_kg},
          {"inertia_kgm2", J},
          {"inradius_m", p.inradius_m},
          {"thrust_coefficient_n", p.thrust_coefficient_n},
          {"torque_coefficient_nm", p.torque_coefficient_nm},
          {"u_min", p.u_min},
          {"u_max", p.u_max},
          {"tube",
           {{"outer_diameter_m", p.tube.outer_diameter_m},
            {"wall_m", p.tube.wall_m},
            {"youngs_modulus_pa", p.tube.youngs_modulus_pa},
            {"shear_modulus_pa", p.tube.shear_modulus_pa}}}};
}

json config_to_json(const Configuration& c) {
  json mods = json::array();
  for (const auto& m : c.modules()) {
    json rotor;
    if (m.rotor == geometry::up_direction()) {
      rotor = "up";
    } else if (m.rotor == geometry::down_direction()) {
      rotor = "down";
    } else {
      const Vector3& e = geometry::rotor_directions()[static_cast<std::size_t>(m.rotor)].eta;
      rotor = {e.x(), e.y(), e.z()};
    }
    mods.push_back({{"lattice", {m.lattice[0], m.lattice[1], m.lattice[2]}},
                    {"rotor", rotor},
                    {"spin", m.spin == Spin::kCW ? "cw" : "ccw"}});
  }
  return {{"format", kConfigFormat},
          {"version", kConfigVersion},
          {"name", c.name()},
          {"module", module_params_to_json(c.params())},
          {"modules", mods}};
}

Configuration load_config_file(const std::string& path, double rotor_tol_deg) {
  const std::string text = read_text_file(path);  // names the file itself
  try {
    return config_from_text(text, rotor_tol_deg);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

std::string config_file_text(const Configuration& c) { return config_to_json(c).dump(2) + "\n"; }

void save_config_file(const Configuration& c, const std::string& path) {
  if (!write_file_atomically(path, config_file_text(c)))
    throw InputError(path + ": cannot write configuration file");
}

Configuration load_config(const std::string& name_or_path, double rotor_tol_deg) {
  if (is_builtin(name_or_path)) return builtin(name_or_path);
  if (std::filesystem::exists(name_or_path)) return load_config_file(name_or_path, rotor_tol_deg);
  std::string known;
  for (const auto& b : builtin_list()) known += (known.empty() ? "" : ", ") + b.name;
  throw InputError("CONFIG '" + name_or_path + "': neither a built-in configuration nor an existing file (built-ins: " +
                   known + ")");
}

}  // namespace dodeca
