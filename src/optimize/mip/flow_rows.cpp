// Eqs. (35)-(37) of Section V.C: the contiguity flow of the placed sites to the root.
#include "rows.hpp"

namespace dodeca::optimize::mip {

void add_flow_rows(const Layout& L, int root, LinearModel& lp) {
  // Also with fixed positions (the rows are then trivially satisfiable).
  const int n = L.n;
  for (int s = 0; s < L.N; ++s) {
    Terms net{{L.chi(s), -1.0}}, outflow{{L.chi(s), -(n - 1.0)}};
    for (std::size_t a = 0; a < L.arcs.size(); ++a) {
      if (L.arcs[a][0] == s) {
        net.push_back({L.flow(static_cast<int>(a)), 1.0});
        outflow.push_back({L.flow(static_cast<int>(a)), 1.0});
      }
      if (L.arcs[a][1] == s) net.push_back({L.flow(static_cast<int>(a)), -1.0});
    }
    lp.add_row(net, -kInf, s == root ? -static_cast<double>(n) : 0.0);
    lp.add_row(outflow, -kInf, 0.0);
  }
}

}  // namespace dodeca::optimize::mip
