#include "dodeca/allocation/problem.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"

namespace dodeca::allocation {

AllocationProblem make_problem(const Configuration& config, std::optional<VectorX> u_h) {
  AllocationProblem p;
  p.M_tt = actuation_matrix(config);
  p.t_h = hover_wrench(config);
  p.u_min = config.params().u_min;
  p.u_max = config.params().u_max;
  p.u_h = std::move(u_h);
  return p;
}

}  // namespace dodeca::allocation
