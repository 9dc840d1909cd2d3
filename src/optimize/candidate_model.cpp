// The model of a candidate: M_tt of Fact II.6 from the module list, its allocation problem, the
// uniform hover input and the hover power.
#include "candidate_model.hpp"

#include <algorithm>
#include <cmath>

#include "dodeca/geometry/lattice.hpp"
#include "dodeca/geometry/rotor_directions.hpp"
#include "dodeca/optimize/scoring.hpp"

namespace dodeca::optimize {

namespace {
/// Exponent of the hover power model P ∝ u^{3/2} (Section III.B.3).
constexpr double kPowerExponent = 1.5;
}  // namespace

ActuationMatrix candidate_actuation(const std::vector<ModuleSpec>& modules, const ModuleParams& params) {
  const int n = static_cast<int>(modules.size());
  Vector3 c = Vector3::Zero();
  std::vector<Vector3> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    p[static_cast<std::size_t>(i)] = geometry::lattice_to_body(modules[static_cast<std::size_t>(i)].lattice);
    c += p[static_cast<std::size_t>(i)];
  }
  c /= std::max(n, 1);
  ActuationMatrix M(6, n);
  for (int i = 0; i < n; ++i) {
    const auto& m = modules[static_cast<std::size_t>(i)];
    M.col(i) = actuation_column(m.rotor, m.spin, (p[static_cast<std::size_t>(i)] - c) * params.inradius_m, params);
  }
  return M;
}

Wrench actuation_column(int rotor, Spin spin, const Vector3& centred_position_m, const ModuleParams& params) {
  const Vector3& eta = geometry::rotor_directions()[static_cast<std::size_t>(rotor)].eta;
  Wrench col;
  col.head<3>() = params.thrust_coefficient_n * eta;
  col.tail<3>() = params.torque_coefficient_nm * spin_sign(spin) * eta +
                  params.thrust_coefficient_n * centred_position_m.cross(eta);
  return col;
}

namespace detail {

allocation::AllocationProblem candidate_problem(const std::vector<ModuleSpec>& modules, const ModuleParams& params) {
  allocation::AllocationProblem ap;
  ap.M_tt = candidate_actuation(modules, params);
  ap.t_h = Wrench::Zero();
  ap.t_h(kFz) = static_cast<double>(modules.size()) * params.mass_kg * kGravity;
  ap.u_min = params.u_min;
  ap.u_max = params.u_max;
  return ap;
}

UniformHover uniform_hover(const allocation::AllocationProblem& ap) {
  UniformHover h;
  const double vertical = ap.M_tt.row(kFz).sum();
  if (!(vertical > 0.0)) {
    h.residual = ap.t_h.norm();
    return h;
  }
  h.u = VectorX::Constant(ap.M_tt.cols(), ap.t_h(kFz) / vertical);
  h.residual = (ap.M_tt * h.u - ap.t_h).norm();
  return h;
}

double hover_power(const VectorX& u) {
  double P = 0.0;
  for (Eigen::Index j = 0; j < u.size(); ++j) P += std::pow(std::max(u(j), 0.0), kPowerExponent);
  return P;
}

}  // namespace detail

}  // namespace dodeca::optimize
