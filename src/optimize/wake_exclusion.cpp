// The wake exclusion of eq. (38) with the wake model of `in_wake` (scoring.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/scoring.hpp"

namespace dodeca::optimize {

bool in_wake(const Vector3& p_x_m, const Vector3& p_y_m, const Vector3& eta_y, double R) {
  const Vector3 d = p_x_m - p_y_m;
  const double a = -d.dot(eta_y);  // distance downstream along −η
  // Distance from p_x to the half-infinite cylinder of radius R: lateral excess over R beside
  // it (a ≥ 0), or the distance to its rim disc upstream (a < 0); in the wake when < R.
  if (a < -R) return false;
  const double rho2 = std::max(d.squaredNorm() - a * a, 0.0);  // squared distance from the axis
  if (rho2 >= 4.0 * R * R) return false;                         // lateral excess ≥ R
  if (a >= 0.0) return true;
  const double lateral = std::max(0.0, std::sqrt(rho2) - R);
  return a * a + lateral * lateral < R * R;
}

std::vector<std::array<int, 2>> wake_violations(const std::vector<ModuleSpec>& modules, const ModuleParams& params,
                                                double R) {
  std::vector<std::array<int, 2>> out;
  const auto& H = geometry::rotor_directions();
  const int n = static_cast<int>(modules.size());
  std::vector<Vector3> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = geometry::lattice_to_body(modules[static_cast<std::size_t>(i)].lattice) * params.inradius_m;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      if (x != y && in_wake(p[static_cast<std::size_t>(x)], p[static_cast<std::size_t>(y)],
                            H[static_cast<std::size_t>(modules[static_cast<std::size_t>(y)].rotor)].eta, R))
        out.push_back({x, y});
  return out;
}

std::optional<std::array<int, 2>> first_wake_violation(const std::vector<ModuleSpec>& modules,
                                                       const ModuleParams& params, double R, int except_source) {
  const auto& H = geometry::rotor_directions();
  const int n = static_cast<int>(modules.size());
  for (int x = 0; x < n; ++x) {
    const Vector3 p_x = geometry::lattice_to_body(modules[static_cast<std::size_t>(x)].lattice) * params.inradius_m;
    for (int y = 0; y < n; ++y) {
      if (x == y || y == except_source) continue;
      const auto& m = modules[static_cast<std::size_t>(y)];
      if (in_wake(p_x, geometry::lattice_to_body(m.lattice) * params.inradius_m,
                  H[static_cast<std::size_t>(m.rotor)].eta, R))
        return std::array<int, 2>{x, y};
    }
  }
  return std::nullopt;
}

std::optional<std::array<int, 2>> first_wake_violation_from(const std::vector<ModuleSpec>& modules,
                                                            const ModuleParams& params, double R, int source) {
  const auto& m = modules[static_cast<std::size_t>(source)];
  const Vector3 p_y = geometry::lattice_to_body(m.lattice) * params.inradius_m;
  const Vector3& eta = geometry::rotor_directions()[static_cast<std::size_t>(m.rotor)].eta;
  for (int x = 0; x < static_cast<int>(modules.size()); ++x)
    if (x != source &&
        in_wake(geometry::lattice_to_body(modules[static_cast<std::size_t>(x)].lattice) * params.inradius_m, p_y, eta, R))
      return std::array<int, 2>{x, source};
  return std::nullopt;
}

}  // namespace dodeca::optimize
