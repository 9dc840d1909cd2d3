// Symmetry breaking for the 120° rotation about z (a symmetry of G_k and of the upward rotors).
#include <set>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "rows.hpp"

namespace dodeca::optimize::mip {

bool rotation_invariant(const std::vector<LatticePoint>& sites, const std::vector<int>& rotors) {
  const std::set<LatticePoint> V(sites.begin(), sites.end());
  bool inv = true;
  for (const auto& s : sites) inv = inv && V.count(geometry::rotate_120_about_z(s));
  const std::set<int> rs(rotors.begin(), rotors.end());
  for (int r : rotors) inv = inv && rs.count(geometry::rotate_rotor_120_about_z(r));
  return inv;
}

bool add_symmetry_rows(const Layout& L, const ModelData& d, LinearModel& lp) {
  if (!rotation_invariant(d.sites, d.rotors)) return false;
  Terms t1, t2;
  for (int s = 0; s < L.N; ++s) {
    const auto& q = d.sites[static_cast<std::size_t>(s)];
    t1.push_back({L.chi(s), static_cast<double>(q[0] - q[1])});
    t2.push_back({L.chi(s), static_cast<double>(q[0] - q[2])});
  }
  lp.add_row(t1, 0, kInf);
  lp.add_row(t2, 0, kInf);
  return true;
}

}  // namespace dodeca::optimize::mip
