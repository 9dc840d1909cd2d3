// Eq. (38) of Section V.D: no module in the wake of another.
#include "rows.hpp"

namespace dodeca::optimize::mip {

void add_wake_rows(const Layout& L, const ModelData& d, double wake_disc_radius_m, LinearModel& lp) {
  for (int x = 0; x < L.N; ++x)
    for (int y = 0; y < L.N; ++y) {
      if (x == y) continue;
      Terms t{{L.chi(x), 1.0}};
      for (int k = 0; k < L.K; ++k)
        if (in_wake(d.x_m[static_cast<std::size_t>(x)], d.x_m[static_cast<std::size_t>(y)], d.eta(k), wake_disc_radius_m))
          t.push_back({L.b(y, k), 1.0});
      if (t.size() > 1) lp.add_row(t, -kInf, 1.0);
    }
}

}  // namespace dodeca::optimize::mip
