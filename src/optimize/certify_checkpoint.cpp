#include "dodeca/optimize/certify_checkpoint.hpp"

#include <cmath>
#include <sstream>

#include "dodeca/atomic_file.hpp"
#include "dodeca/config/config_io.hpp"
#include "dodeca/config/json_text.hpp"
#include "dodeca/optimize/certify.hpp"
#include "dodeca/status.hpp"

namespace dodeca::optimize {
namespace {

using nlohmann::json;

/// The format's name and version: a file without them is not a checkpoint.
constexpr const char* kFormat = "dodeca-certify-checkpoint";
constexpr int kVersion = 1;

json point_json(const LatticePoint& p) { return json::array({p[0], p[1], p[2]}); }

LatticePoint point_of(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw InputError(where + ": expected [i, j, k]");
  LatticePoint p{};
  for (std::size_t k = 0; k < 3; ++k) {
    if (!j[k].is_number_integer()) throw InputError(where + ": expected integers");
    p[k] = j[k].get<int>();
  }
  return p;
}

const json& key(const json& j, const char* name, const std::string& where) {
  if (!j.contains(name)) throw InputError(where + ": missing key '" + name + "'");
  return j[name];
}

}  // namespace

std::string certify_fingerprint(const CertifyOptions& o, const ModuleParams& params) {
  const Constraints& k = o.constraints;
  std::ostringstream s;
  s.precision(17);
  s << "modules " << o.modules << "; objective " << to_string(o.objective) << "; relative_gap " << o.relative_gap
    << "; directions " << o.directions << "; dof " << k.dof << "; layers " << k.max_layers << "; wake " << k.wake
    << " " << k.wake_disc_radius_m << "; hover " << (k.hover == HoverMode::kUniform ? "uniform" : "min-norm")
    << "; max_hover_deflection " << k.max_hover_deflection_m << "; min_authority";
  for (const MinAuthority& m : k.min_authority) s << " " << static_cast<int>(m.axis) << "=" << m.value;
  s << "; rotors";
  for (int r : k.allowed_rotors) s << " " << r;
  s << "; module " << module_params_to_json(params).dump();
  return s.str();
}

json to_json(const CertifyCheckpoint& c) {
  json best = json::array(), done = json::array();
  for (const ModuleSpec& m : c.best)
    best.push_back({m.lattice[0], m.lattice[1], m.lattice[2], m.rotor, m.spin == Spin::kCW ? "cw" : "ccw"});
  for (const auto& a : c.done) {
    json pts = json::array();
    for (const LatticePoint& p : a) pts.push_back(point_json(p));
    done.push_back(std::move(pts));
  }
  return {{"format", kFormat},
          {"version", kVersion},
          {"fingerprint", c.fingerprint},
          {"best", best},
          {"done_bound", std::isfinite(c.done_bound) ? json(c.done_bound) : json(nullptr)},
          {"seconds", c.seconds},
          {"nodes", c.nodes},
          {"done", done}};
}

CertifyCheckpoint checkpoint_from_json(const json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    throw InputError(where + ": not a certify checkpoint (written by `dodeca optimize --method certify --checkpoint`)");
  if (key(j, "version", where) != kVersion)
    throw InputError(where + ": checkpoint version " + j["version"].dump() + ", this dodeca reads " +
                     std::to_string(kVersion));
  CertifyCheckpoint c;
  try {
    c.fingerprint = key(j, "fingerprint", where).get<std::string>();
    for (const json& m : key(j, "best", where)) {
      if (!m.is_array() || m.size() != 5) throw InputError(where + ": best: expected [i, j, k, rotor, spin] per module");
      c.best.push_back({point_of(json::array({m[0], m[1], m[2]}), where + ": best"), m[3].get<int>(),
                        m[4] == "ccw" ? Spin::kCCW : Spin::kCW});
    }
    const json& b = key(j, "done_bound", where);
    c.done_bound = b.is_null() ? -std::numeric_limits<double>::infinity() : b.get<double>();
    c.seconds = key(j, "seconds", where).get<double>();
    c.nodes = key(j, "nodes", where).get<long long>();
    for (const json& a : key(j, "done", where)) {
      std::vector<LatticePoint> pts;
      for (const json& p : a) pts.push_back(point_of(p, where + ": done"));
      c.done.push_back(std::move(pts));
    }
  } catch (const json::exception& e) {
    throw InputError(where + ": " + e.what());
  }
  if (!std::isfinite(c.seconds) || c.seconds < 0.0 || c.nodes < 0)
    throw InputError(where + ": seconds and nodes must be finite and >= 0");
  return c;
}

void save_checkpoint(const CertifyCheckpoint& c, const std::string& path) {
  if (!write_file_atomically(path, to_json(c).dump() + "\n"))
    throw InputError("--checkpoint " + path + ": cannot write the file");
}

CertifyCheckpoint load_checkpoint(const std::string& path) {
  const std::string text = read_text_file(path);
  return checkpoint_from_json(parse_json_strict(text, "checkpoint"), "--resume " + path);
}

}  // namespace dodeca::optimize
