// Hover with a uniform input ū in the mixed-integer model (Program V.1's u^h = ū 1).
#include "rows.hpp"

namespace dodeca::optimize::mip {

void add_hover_rows(const Layout& L, const ModelData& d, LinearModel& lp) {
  const double umax = d.u_max;
  // w_{s,k} = ū b_{s,k} by big-M, aggregated per site: ws_s = Σ_k w_{s,k} = ū χ_s.
  for (int s = 0; s < L.N; ++s) {
    Terms agg{{L.ws(s), -1.0}};
    for (int k = 0; k < L.K; ++k) {
      agg.push_back({L.w(s, k), 1.0});
      lp.add_row({{L.w(s, k), 1.0}, {L.b(s, k), -umax}}, -kInf, 0.0);
    }
    lp.add_row(agg, 0, 0);
    lp.add_row({{L.ws(s), 1.0}, {L.ubar, -1.0}}, -kInf, 0.0);
    lp.add_row({{L.ws(s), 1.0}, {L.ubar, -1.0}, {L.chi(s), -umax}}, -umax, kInf);
    lp.add_row({{L.ws(s), 1.0}, {L.chi(s), -umax}}, -kInf, 0.0);
  }
  const double W = d.weight;
  const int n = d.n;
  for (int i = 0; i < 6; ++i) {
    Terms t;
    for (int s = 0; s < L.N; ++s)
      for (int k = 0; k < L.K; ++k) t.push_back({L.w(s, k), d.column(s, k)(i)});
    // Torque about the centre: + z × (0, 0, W) with z = −(1/n) Σ x_s χ_s: (W z_y, −W z_x, 0).
    if (i == 3)
      for (int s = 0; s < L.N; ++s) t.push_back({L.chi(s), -W / n * d.x_m[static_cast<std::size_t>(s)].y()});
    if (i == 4)
      for (int s = 0; s < L.N; ++s) t.push_back({L.chi(s), W / n * d.x_m[static_cast<std::size_t>(s)].x()});
    const double rhs = i == 2 ? W : 0.0;
    lp.add_row(t, rhs, rhs);
  }
}

}  // namespace dodeca::optimize::mip
