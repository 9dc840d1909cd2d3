// The initial polyhedral outer approximation of the cones of Program V.1.
#include <algorithm>

#include "rows.hpp"

namespace dodeca::optimize::mip {

std::vector<Vector3> initial_directions(int count) {
  std::vector<Vector3> axes, edges, corners;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        const int nz = (a != 0) + (b != 0) + (c != 0);
        if (nz == 0) continue;
        (nz == 1 ? axes : nz == 2 ? edges : corners).push_back(Vector3(a, b, c).normalized());
      }
  std::vector<Vector3> all = axes;
  all.insert(all.end(), edges.begin(), edges.end());
  all.insert(all.end(), corners.begin(), corners.end());
  all.resize(std::min<std::size_t>(all.size(), static_cast<std::size_t>(std::max(6, count))));
  return all;
}

void add_initial_cone_rows(const Layout& L, const ModelData& d, int site_directions, int option_directions,
                           LinearModel& lp) {
  const double umin = d.u_min, umax = d.u_max;
  const std::vector<Vector3> dirs = initial_directions(site_directions);
  const std::vector<Vector3> odirs = initial_directions(option_directions);
  for (int s = 0; s < L.N; ++s) {
    if (!L.perspective) {  // with it, implied by the option cones at integral points (triangle inequality)
      for (const auto& g : dirs) {
        lp.add_row({{L.d(s, 0), g.x()}, {L.d(s, 1), g.y()}, {L.d(s, 2), g.z()}, {L.ubar, -1.0}}, -kInf, -umin);
        lp.add_row({{L.d(s, 0), g.x()}, {L.d(s, 1), g.y()}, {L.d(s, 2), g.z()}, {L.ubar, 1.0}}, -kInf, umax);
      }
      continue;
    }
    for (int k = 0; k < L.K; ++k) {
      // w_{s,k} = ū b_{s,k} with u_min ≤ ū: w ≥ u_min b (implied by the option cones, kept for the LP).
      lp.add_row({{L.w(s, k), 1.0}, {L.b(s, k), -umin}}, 0.0, kInf);
      for (const auto& g : odirs) {
        lp.add_row({{L.q(s, k, 0), g.x()}, {L.q(s, k, 1), g.y()}, {L.q(s, k, 2), g.z()}, {L.w(s, k), -1.0}, {L.b(s, k), umin}},
                   -kInf, 0.0);
        lp.add_row({{L.q(s, k, 0), g.x()}, {L.q(s, k, 1), g.y()}, {L.q(s, k, 2), g.z()}, {L.w(s, k), 1.0}, {L.b(s, k), -umax}},
                   -kInf, 0.0);
      }
    }
  }
}

}  // namespace dodeca::optimize::mip
