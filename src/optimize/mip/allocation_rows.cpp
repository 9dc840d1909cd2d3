// Fact V.2: M_tt C = H made linear, for the torque columns (scaled by r) and the force columns.
#include "rows.hpp"

namespace dodeca::optimize::mip {

namespace {
/// Rows of M_tt outside range(H) vanish for 4DOF (H the projector on f_z and the torques).
bool outside_range(int dof, int i) { return dof == 4 && (i == 0 || i == 1); }
}  // namespace

void add_torque_allocation_rows(const Layout& L, const ModelData& d, LinearModel& lp) {
  const double Md = d.Md;
  for (int s = 0; s < L.N; ++s)
    for (int cc = 0; cc < 3; ++cc) {
      Terms t{{L.d(s, cc), -1.0}};
      for (int k = 0; k < L.K; ++k) {
        t.push_back({L.q(s, k, cc), 1.0});
        lp.add_row({{L.q(s, k, cc), 1.0}, {L.b(s, k), -Md}}, -kInf, 0.0);
        lp.add_row({{L.q(s, k, cc), 1.0}, {L.b(s, k), Md}}, 0.0, kInf);
      }
      lp.add_row(t, 0, 0);
    }
  for (int cc = 0; cc < 3; ++cc)
    for (int i = 0; i < 6; ++i) {
      if (outside_range(d.dof, i)) continue;
      Terms t;
      for (int s = 0; s < L.N; ++s)
        for (int k = 0; k < L.K; ++k) t.push_back({L.q(s, k, cc), d.column(s, k)(i)});
      if (i == 3 + cc) t.push_back({L.r, -1.0});
      lp.add_row(t, 0, 0);
    }
}

void add_force_allocation_rows(const Layout& L, const ModelData& d, LinearModel& lp) {
  const double Mf = d.Mf;
  const int n = d.n;
  // M_to(0) C_f = −[z]× E_f = −(1/n) Σ (e_c × x_s) χ_s · (−1).
  for (int f = 0; f < L.fcols; ++f) {
    const int axis = L.force_axes[static_cast<std::size_t>(f)];
    Vector3 e = Vector3::Zero();
    e(axis) = 1.0;
    for (int s = 0; s < L.N; ++s)
      for (int k = 0; k < L.K; ++k) {
        lp.add_row({{L.p(s, k, f), 1.0}, {L.b(s, k), -Mf}}, -kInf, 0.0);
        lp.add_row({{L.p(s, k, f), 1.0}, {L.b(s, k), Mf}}, 0.0, kInf);
      }
    for (int i = 0; i < 6; ++i) {
      if (outside_range(d.dof, i)) continue;
      Terms t;
      for (int s = 0; s < L.N; ++s)
        for (int k = 0; k < L.K; ++k) t.push_back({L.p(s, k, f), d.column(s, k)(i)});
      if (i >= 3)
        for (int s = 0; s < L.N; ++s) t.push_back({L.chi(s), e.cross(d.x_m[static_cast<std::size_t>(s)])(i - 3) / n});
      const double rhs = i == axis ? 1.0 : 0.0;
      lp.add_row(t, rhs, rhs);
    }
  }
}

}  // namespace dodeca::optimize::mip
