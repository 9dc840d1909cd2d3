// Eqs. (32)-(33) of Section V.B: one option per placed site, n modules.
#include "rows.hpp"

namespace dodeca::optimize::mip {

void add_placement_rows(const Layout& L, LinearModel& lp) {
  for (int s = 0; s < L.N; ++s) {
    Terms t{{L.chi(s), -1.0}};
    for (int k = 0; k < L.K; ++k) t.push_back({L.b(s, k), 1.0});
    lp.add_row(t, 0, 0);
  }
  Terms t;
  for (int s = 0; s < L.N; ++s) t.push_back({L.chi(s), 1.0});
  lp.add_row(t, L.n, L.n);
}

}  // namespace dodeca::optimize::mip
