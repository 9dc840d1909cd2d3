#include "dodeca/api/evaluate.hpp"

#include <cmath>
#include <regex>

#include "dodeca/allocation/problem.hpp"
#include "dodeca/api/allocate.hpp"
#include "dodeca/api/json.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/geometry/dodecahedron.hpp"
#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/status.hpp"

namespace dodeca::api {
namespace {

/// Authority of C = M_tt⁺ (the allocate entry point, closed form) and of Program III.2's optimum.
/// Program III.2 is Program III.3 with Q = I; it is solved here by the Lawson minimax of the
/// optimisation library (a certified bracket in well under a millisecond for 16 modules) rather
/// than Ipopt (tens of milliseconds), because the panel recomputes it after every edit. Its
/// radius agrees with `dodeca allocate --method sphere` to the bracket; the per-axis authority is
/// that of the C it returns (the optimal C is not unique).
EvaluateAuthority authority_of(const Configuration& c, const EvaluateRequest& q) {
  EvaluateAuthority a;
  AllocateRequest pinv;
  pinv.method = "pinv";
  pinv.global_authority = false;
  try {
    const AllocateReport r = allocate(c, pinv);
    a.pinv = r.summary.authority;
    a.pinv_radius = r.summary.radius;
    optimize::ScoreOptions so;
    so.minimax_tolerance = q.sphere_tolerance;
    const optimize::MinimaxResult m = optimize::minimax_ellipse(r.problem, Matrix6::Identity(), so);
    a.sphere = allocation::authority(r.problem, m.C);
    a.sphere_radius = m.radius;
    a.sphere_upper = m.upper;
    a.sphere_converged = m.converged;
    a.sphere_iterations = m.iterations;
    a.available = true;
  } catch (const InfeasibleError& e) {
    a.message = e.what();
  }
  return a;
}

Vector3 site_position_m(const Configuration& c, const LatticePoint& q) {
  return geometry::lattice_to_body(q) * c.params().inradius_m;
}

}  // namespace

std::string EvaluateRequest::validate() const {
  if (!(sphere_tolerance > 0.0 && sphere_tolerance < 1.0))
    return "sphere_tolerance: must be in (0, 1), got " + plain(sphere_tolerance);
  if (overlap_segments < 8 || overlap_segments > 4096)
    return "overlap_segments: expected 8..4096, got " + std::to_string(overlap_segments);
  if (!(wake_disc_radius_m > 0.0 && std::isfinite(wake_disc_radius_m)))
    return "wake_disc_radius_m: must be finite and > 0, got " + plain(wake_disc_radius_m);
  return {};
}

std::string json_path_of(const std::string& message) {
  static const std::regex kPath(R"(^([A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\]|\.[A-Za-z_][A-Za-z0-9_]*)*): )");
  std::smatch m;
  return std::regex_search(message, m, kPath) ? m[1].str() : std::string();
}

std::vector<int> feasible_rotors(const Configuration& c, const LatticePoint& site, double R,
                                 std::vector<int>* in_wake_of, int skip) {
  const auto& H = geometry::rotor_directions();
  const Vector3 p_new = site_position_m(c, site);
  std::vector<Vector3> p(static_cast<std::size_t>(c.size()));
  std::vector<int> upstream;
  for (int i = 0; i < c.size(); ++i) {
    const auto& m = c.modules()[static_cast<std::size_t>(i)];
    p[static_cast<std::size_t>(i)] = site_position_m(c, m.lattice);
    if (i != skip && optimize::in_wake(p_new, p[static_cast<std::size_t>(i)], H[static_cast<std::size_t>(m.rotor)].eta, R))
      upstream.push_back(i);
  }
  std::vector<int> out;
  if (upstream.empty()) {
    for (const auto& d : H) {
      bool clear = true;
      for (int i = 0; i < c.size() && clear; ++i)
        clear = i == skip || !optimize::in_wake(p[static_cast<std::size_t>(i)], p_new, d.eta, R);
      if (clear) out.push_back(d.index);
    }
  }
  if (in_wake_of) *in_wake_of = std::move(upstream);
  return out;
}

EvaluateReport evaluate(const Configuration& c, const EvaluateRequest& q) {
  if (std::string why = q.validate(); !why.empty()) throw InputError(why);
  EvaluateReport r;
  r.request = q;
  r.valid = true;
  r.info = info(c);
  if (q.authority) r.authority = authority_of(c, q);
  r.wake = optimize::wake_violations(c.modules(), c.params(), q.wake_disc_radius_m);
  render::OverlapOptions oo;
  oo.segments = q.overlap_segments;
  r.overlaps = render::rotor_overlaps(c, oo);
  r.module_rotors.resize(static_cast<std::size_t>(c.size()));
  r.module_in_wake_of.resize(static_cast<std::size_t>(c.size()));
  for (int i = 0; i < c.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    r.module_rotors[k] = feasible_rotors(c, c.modules()[k].lattice, q.wake_disc_radius_m, &r.module_in_wake_of[k], i);
  }
  if (q.free_sites) {
    // Layers of the sites on the origin of Configuration::layer (the lowest module layer = 0).
    const int min_layer = geometry::layer_of(c.modules()[0].lattice) - c.layer(0);
    for (const LatticePoint& s : free_sites(c)) {
      FreeSite f;
      f.lattice = s;
      f.position_m = (geometry::lattice_to_body(s) + c.offset()) * c.params().inradius_m;
      f.layer = geometry::layer_of(s) - min_layer;
      f.rotors = feasible_rotors(c, s, q.wake_disc_radius_m, &f.in_wake_of);
      r.sites.push_back(std::move(f));
    }
  }
  return r;
}

EvaluateReport evaluate(const nlohmann::json& config, const EvaluateRequest& q) {
  if (std::string why = q.validate(); !why.empty()) throw InputError(why);
  std::optional<Configuration> c;
  try {
    c = config_from_json(config);
  } catch (const InputError& e) {
    EvaluateReport r;
    r.request = q;
    r.error = e.what();
    r.error_path = json_path_of(r.error);
    return r;
  }
  return evaluate(*c, q);
}

namespace {

nlohmann::json authority_object(const EvaluateAuthority& a) {
  nlohmann::json j = {{"available", a.available}, {"message", a.message}, {"pinv", nullptr}, {"sphere", nullptr}};
  if (!a.available) return j;
  j["pinv"] = authority_json(a.pinv);
  j["pinv"]["radius"] = num(a.pinv_radius);
  j["sphere"] = authority_json(a.sphere);
  j["sphere"]["radius"] = num(a.sphere_radius);
  j["sphere"]["upper"] = num(a.sphere_upper);
  j["sphere"]["converged"] = a.sphere_converged;
  j["sphere"]["iterations"] = a.sphere_iterations;
  return j;
}

/// The module frame for a 3-D view: D's vertices (inradius units) and edges, and the matrix that
/// maps lattice coordinates to body positions (inradius units, before centring).
nlohmann::json module_geometry_json() {
  const auto& d = geometry::dodecahedron();
  nlohmann::json v = nlohmann::json::array(), e = nlohmann::json::array(), l = nlohmann::json::array();
  for (const auto& p : d.vertices) v.push_back(vector3_json(p));
  for (const auto& ed : d.edges) e.push_back({ed[0], ed[1]});
  for (int r = 0; r < 3; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < 3; ++k) {
      LatticePoint q{0, 0, 0};
      q[static_cast<std::size_t>(k)] = 1;
      row.push_back(geometry::lattice_to_body(q)(r));
    }
    l.push_back(row);
  }
  return {{"vertices", v}, {"edges", e}, {"lattice_matrix", l}, {"rotor_disc_radius_m", render::kPropellerRadiusM}};
}

nlohmann::json directions_json() {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& d : geometry::rotor_directions())
    a.push_back({{"index", d.index}, {"rotor", vector3_json(d.eta)}, {"tilt_deg", d.tilt_deg},
                 {"azimuth_deg", d.azimuth_deg}});
  return a;
}

}  // namespace

nlohmann::json to_json(const EvaluateReport& r) {
  static const nlohmann::json kDirections = directions_json();
  static const nlohmann::json kGeometry = module_geometry_json();
  nlohmann::json j = {{"valid", r.valid}, {"rotor_directions", kDirections}, {"module_geometry", kGeometry}};
  if (!r.valid) {
    j["error"] = {{"message", r.error}, {"path", r.error_path}};
    return j;
  }
  j["error"] = nullptr;
  j["info"] = to_json(*r.info);
  j["authority"] = r.request.authority ? authority_object(r.authority) : nlohmann::json(nullptr);
  nlohmann::json wake = nlohmann::json::array();
  for (const auto& w : r.wake) wake.push_back({{"module", w[0]}, {"in_wake_of", w[1]}});
  j["wake_conflicts"] = wake;
  nlohmann::json ov = nlohmann::json::array();
  for (const auto& o : r.overlaps)
    ov.push_back({{"i", o.i}, {"j", o.j}, {"fraction", num(o.fraction)}, {"area_m2", num(o.area_m2)},
                  {"height_difference_m", num(o.height_difference_m)}});
  j["rotor_overlaps"] = ov;
  nlohmann::json sites = nlohmann::json::array();
  for (const auto& s : r.sites)
    sites.push_back({{"lattice", {s.lattice[0], s.lattice[1], s.lattice[2]}}, {"position_m", vector3_json(s.position_m)},
                     {"layer", s.layer}, {"in_wake_of", s.in_wake_of}, {"rotors", s.rotors}});
  j["free_sites"] = sites;
  j["module_rotors"] = r.module_rotors;
  j["module_in_wake_of"] = r.module_in_wake_of;
  j["module_geometry"]["inradius_m"] = r.info->config.params().inradius_m;
  return j;
}

}  // namespace dodeca::api
