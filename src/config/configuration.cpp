#include "dodeca/config/configuration.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotation_group.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/status.hpp"

namespace dodeca {
namespace {

std::string lattice_str(const LatticePoint& q) {
  std::ostringstream s;
  s << "[" << q[0] << ", " << q[1] << ", " << q[2] << "]";
  return s.str();
}

}  // namespace

std::vector<std::vector<int>> connected_components(const std::vector<LatticePoint>& points) {
  std::map<LatticePoint, int> index;
  for (std::size_t i = 0; i < points.size(); ++i) index.emplace(points[i], static_cast<int>(i));
  std::vector<int> comp(points.size(), -1);
  std::vector<std::vector<int>> out;
  for (std::size_t s = 0; s < points.size(); ++s) {
    if (comp[s] >= 0) continue;
    const int c = static_cast<int>(out.size());
    out.emplace_back();
    std::vector<int> stack{static_cast<int>(s)};
    comp[s] = c;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      out.back().push_back(i);
      for (const auto& d : geometry::neighbour_offsets()) {
        const LatticePoint& p = points[static_cast<std::size_t>(i)];
        const LatticePoint q{p[0] + d[0], p[1] + d[1], p[2] + d[2]};
        auto it = index.find(q);
        if (it != index.end() && comp[static_cast<std::size_t>(it->second)] < 0) {
          comp[static_cast<std::size_t>(it->second)] = c;
          stack.push_back(it->second);
        }
      }
    }
    std::sort(out.back().begin(), out.back().end());
  }
  return out;
}

Configuration Configuration::create(std::string name, std::vector<ModuleSpec> modules, ModuleParams params) {
  if (modules.empty()) throw InputError("modules: the configuration has no modules");
  if (auto e = params.validate(); !e.empty()) throw InputError(e);
  const int n_dir = static_cast<int>(geometry::rotor_directions().size());
  std::map<LatticePoint, int> seen;
  std::vector<LatticePoint> pts;
  for (std::size_t i = 0; i < modules.size(); ++i) {
    const auto& m = modules[i];
    const std::string where = "modules[" + std::to_string(i) + "]";
    if (!geometry::is_lattice_point(m.lattice))
      throw InputError(where + ".lattice: " + lattice_str(m.lattice) +
                       " has odd parity (i + j + k must be even, Fact II.4)");
    if (auto [it, ok] = seen.emplace(m.lattice, static_cast<int>(i)); !ok)
      throw InputError(where + ".lattice: " + lattice_str(m.lattice) + " is already occupied by modules[" +
                       std::to_string(it->second) + "] (positions must be distinct, Definition II.10)");
    if (m.rotor < 0 || m.rotor >= n_dir)
      throw InputError(where + ".rotor: direction index " + std::to_string(m.rotor) + " is not in H (0.." +
                       std::to_string(n_dir - 1) + ")");
    if (m.spin != Spin::kCW && m.spin != Spin::kCCW) throw InputError(where + ".spin: must be cw or ccw");
    pts.push_back(m.lattice);
  }
  const auto comps = connected_components(pts);
  if (comps.size() > 1) {
    std::ostringstream s;
    s << "modules: the configuration is disconnected (Definition II.10): " << comps.size() << " components:";
    for (std::size_t c = 0; c < comps.size(); ++c) {
      s << (c ? "; " : " ") << "{";
      for (std::size_t k = 0; k < comps[c].size(); ++k) s << (k ? ", " : "") << comps[c][k];
      s << "}";
    }
    throw InputError(s.str());
  }

  Configuration c;
  c.name_ = std::move(name);
  c.modules_ = std::move(modules);
  c.params_ = std::move(params);
  // Centring (Definition II.9): p_i = x_i + z with Σ p_i = 0.
  Vector3 mean = Vector3::Zero();
  for (const auto& m : c.modules_) mean += geometry::lattice_to_body(m.lattice);
  mean /= static_cast<double>(c.modules_.size());
  c.z_ = -mean;
  std::set<int> layers;
  for (const auto& m : c.modules_) {
    c.p_BM_.push_back(geometry::lattice_to_body(m.lattice) + c.z_);
    layers.insert(geometry::layer_of(m.lattice));
  }
  c.min_layer_ = *layers.begin();
  c.num_layers_ = static_cast<int>(layers.size());
  return c;
}

const Vector3& Configuration::rotor(int i) const {
  return geometry::rotor_directions().at(static_cast<std::size_t>(modules_.at(static_cast<std::size_t>(i)).rotor)).eta;
}

int Configuration::layer(int i) const {
  return geometry::layer_of(modules_.at(static_cast<std::size_t>(i)).lattice) - min_layer_;
}

Configuration Configuration::with_params(ModuleParams params) const { return create(name_, modules_, std::move(params)); }

Configuration Configuration::translated(const LatticePoint& d) const {
  if (!geometry::is_lattice_point(d)) throw InputError("translation: " + lattice_str(d) + " has odd parity");
  auto mods = modules_;
  for (auto& m : mods) m.lattice = {m.lattice[0] + d[0], m.lattice[1] + d[1], m.lattice[2] + d[2]};
  return create(name_, std::move(mods), params_);
}

Configuration Configuration::rotated_120() const {
  // The 120° rotation about +z belongs to S^D, so it maps H to H and the lattice to itself.
  auto mods = modules_;
  for (auto& m : mods) {
    m.lattice = geometry::rotate_120_about_z(m.lattice);
    m.rotor = geometry::rotate_rotor_120_about_z(m.rotor);
  }
  return create(name_, std::move(mods), params_);
}

Configuration Configuration::with_module(const ModuleSpec& module) const {
  auto mods = modules_;
  mods.push_back(module);
  return create(name_, std::move(mods), params_);
}

std::vector<LatticePoint> free_sites(const Configuration& c) {
  std::set<LatticePoint> occupied, free;
  for (const auto& m : c.modules()) occupied.insert(m.lattice);
  for (const auto& m : c.modules())
    for (const auto& d : geometry::neighbour_offsets()) {
      const LatticePoint q{m.lattice[0] + d[0], m.lattice[1] + d[1], m.lattice[2] + d[2]};
      if (!occupied.count(q)) free.insert(q);
    }
  return {free.begin(), free.end()};
}

Configuration Configuration::without_module(int i) const {
  if (i < 0 || i >= size()) throw InputError("without_module: index " + std::to_string(i) + " out of range");
  auto mods = modules_;
  mods.erase(mods.begin() + i);
  return create(name_, std::move(mods), params_);
}

}  // namespace dodeca
