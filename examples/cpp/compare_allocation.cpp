// Compares the four allocation methods of Section III.B on a built-in configuration:
//   pinv     the pseudo-inverse M_tt+ (Fact III.2)
//   sphere   Program III.2, the proper C with the largest sphere around hover inside T_C
//   ellipse  Program III.3 with Q_s = diag(I/s, s I) (Section III.C)
//   power    Program III.4, the proper C with the least maximum average power (eq. 15)
// For each: the radius of the largest sphere and of the largest Q_s ellipse its C leaves, the
// authority on the thrust and torque subspaces (Definition III.6) and the maximum average power.
// Each program is optimal in its own column, which is what a reader should see in the table.
//
// Usage: compare_allocation [BUILTIN [S]]   (default omni-12, s = 10)

#include <cstdio>
#include <cstdlib>
#include <string>

#include "dodeca/allocation/allocate.hpp"
#include "dodeca/config/builtins.hpp"
#include "example_main.hpp"

int main(int argc, char** argv) {
  namespace al = dodeca::allocation;
  const std::string name = argc > 1 ? argv[1] : "omni-12";
  const double s = argc > 2 ? std::atof(argv[2]) : 10.0;
  return run_example([&] {
    const dodeca::Configuration c = dodeca::builtin(name);
    const al::PreparedProblem p = al::prepare(al::make_problem(c));
    const dodeca::Matrix6 Qs = al::ellipse_Qs(s);
    std::printf("%s: %d modules, %dDOF, ellipse s = %g\n", name.c_str(), c.size(), p.rank, s);
    std::printf("method   status    sphere_r    ellipse_r   thrust_3d_N  torque_3d_Nm  max_avg_power\n");
    for (const al::Method m : {al::Method::kPinv, al::Method::kSphere, al::Method::kEllipse, al::Method::kPower}) {
      al::AllocateOptions o;
      o.method = m;
      o.s = s;
      const al::AllocationSummary r = al::allocate(p, o);
      const dodeca::AllocationMatrix& C = r.result.C;
      std::printf("%-8s %-9s %-11.8f %-11.8f %-12.4f %-13.4f %.8f\n", al::to_string(m),
                  dodeca::to_string(r.result.status), al::ellipse_radius(p, C, dodeca::Matrix6::Identity()),
                  al::ellipse_radius(p, C, Qs), r.authority[al::Subspace::kThrust3d],
                  r.authority[al::Subspace::kTorque3d], r.max_avg_power);
    }
  });
}
