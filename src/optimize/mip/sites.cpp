#include "sites.hpp"

#include <algorithm>
#include <cstdlib>
#include <set>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "model.hpp"

namespace dodeca::optimize {

std::vector<LatticePoint> graph_sites(int k) {
  std::set<LatticePoint> V{{0, 0, 0}};
  std::vector<LatticePoint> frontier{{0, 0, 0}};
  for (int i = 0; i < k; ++i) {
    std::vector<LatticePoint> next;
    for (const auto& x : frontier)
      for (const auto& d : geometry::neighbour_offsets()) {
        const LatticePoint y = geometry::operator+(x, d);
        if (V.insert(y).second) next.push_back(y);
      }
    frontier.swap(next);
  }
  return {V.begin(), V.end()};
}

namespace mip {

namespace {
bool within_layers(const LatticePoint& p, int max_layers) {
  return max_layers <= 0 || std::abs(geometry::layer_of(p)) < max_layers;
}
}  // namespace

bool start_fits(const std::vector<ModuleSpec>& start, const std::vector<LatticePoint>& sites) {
  const std::set<LatticePoint> V(sites.begin(), sites.end());
  std::vector<LatticePoint> pts;
  for (const auto& x : start) pts.push_back(x.lattice);
  for (int rot = 0; rot < 3; ++rot) {
    for (const auto& r : pts) {
      bool all = true;
      for (const auto& x : pts) all = all && V.count(LatticePoint{x[0] - r[0], x[1] - r[1], x[2] - r[2]});
      if (all) return true;
    }
    for (auto& x : pts) x = geometry::rotate_120_about_z(x);
  }
  return false;
}

int extend_by_start(std::vector<LatticePoint>& sites, const std::vector<ModuleSpec>& start, int max_layers) {
  std::size_t centre = 0;
  double best_radius = kInf;
  for (std::size_t i = 0; i < start.size(); ++i) {
    double radius = 0.0;
    for (const auto& x : start)
      radius = std::max(radius, (geometry::lattice_to_body(x.lattice) - geometry::lattice_to_body(start[i].lattice)).norm());
    if (radius < best_radius) {
      best_radius = radius;
      centre = i;
    }
  }
  std::set<LatticePoint> V(sites.begin(), sites.end());
  const std::size_t before = V.size();
  for (const auto& x : start) {
    LatticePoint p{x.lattice[0] - start[centre].lattice[0], x.lattice[1] - start[centre].lattice[1],
                   x.lattice[2] - start[centre].lattice[2]};
    for (int t = 0; t < 3; ++t) {
      if (within_layers(p, max_layers)) V.insert(p);
      p = geometry::rotate_120_about_z(p);
    }
  }
  sites.assign(V.begin(), V.end());
  return static_cast<int>(V.size() - before);
}

SiteSet candidate_sites(const MipOptions& o) {
  SiteSet out;
  std::vector<LatticePoint>& sites = out.points;
  sites = o.sites ? *o.sites : graph_sites(o.graph_radius >= 0 ? o.graph_radius : o.modules / 2);
  // Layers: restrict to layers within ±(L − 1) of the root (the layer-count rows do the rest).
  if (o.constraints.max_layers > 0) {
    std::vector<LatticePoint> kept;
    for (const auto& s : sites)
      if (within_layers(s, o.constraints.max_layers)) kept.push_back(s);
    sites.swap(kept);
  }
  // A warm start outside G_k (for no choice of root) extends the site set.
  if (o.start && !o.sites && !o.fixed_positions && !start_fits(*o.start, sites)) {
    const int added = extend_by_start(sites, *o.start, o.constraints.max_layers);
    out.note = "sites G_k extended by " + std::to_string(added) + " points of the start; ";
  }
  std::sort(sites.begin(), sites.end());
  if (static_cast<int>(sites.size()) > o.max_sites)
    throw InputError("--method mip: " + std::to_string(sites.size()) + " sites exceed max_sites = " +
                     std::to_string(o.max_sites) + " (lower the graph radius)");
  out.root = static_cast<int>(std::find(sites.begin(), sites.end(), LatticePoint{0, 0, 0}) - sites.begin());
  return out;
}

std::vector<int> candidate_rotors(const Constraints& c) {
  std::vector<int> rotors = c.allowed_rotors.empty() ? upward_rotors() : c.allowed_rotors;
  if (c.dof == 4)
    rotors.erase(std::remove_if(rotors.begin(), rotors.end(), [](int r) { return r != geometry::up_direction(); }),
                 rotors.end());
  return rotors;
}

}  // namespace mip
}  // namespace dodeca::optimize
